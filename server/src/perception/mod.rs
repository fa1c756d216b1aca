//! Perception: LiDAR cloud → normals → ground/object split → DBSCAN clusters → boxes and slope
//! (paper III-C and V "Vision"). Work in progress.
