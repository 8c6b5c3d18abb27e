//! Coarse-grained profiles along an axis.
