//! Kino-dynamic motion optimization (work in progress).
