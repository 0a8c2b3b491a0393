//! White noise (lecture 8.1). (Being written.)
