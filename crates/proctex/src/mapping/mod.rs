//! Inverse mapping functions [x,y,z] -> [u,v] (lecture 2). (Being written.)
