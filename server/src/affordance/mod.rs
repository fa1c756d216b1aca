//! Pose affordance: Algorithm 1 (base-pose goal), contact-point strategies, Algorithm 2 (push spline)
//! (paper III-C). Work in progress.
