//! Simulated facility (placeholder until the plants land).
