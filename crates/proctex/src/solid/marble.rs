//! Marble (lecture 10). (Being written.)
