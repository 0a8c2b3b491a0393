//! Table (bitmap) textures (lecture 5). (Being written.)
