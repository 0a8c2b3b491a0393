//! Wood (lecture 9). (Being written.)
