//! Power spectrum analysis. (Being written.)
