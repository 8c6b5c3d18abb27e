//! Time-driven soft-sphere engine: neighbour search, contact forces, integration.
