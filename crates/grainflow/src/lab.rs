//! The binary-collision laboratory behind `grainflow collide` (chapter Figs. 25-2 to 25-8).
