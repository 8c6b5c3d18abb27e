//! Measurement: stress tensor, temperature, block averages.
