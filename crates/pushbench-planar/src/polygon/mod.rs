//! Polygons (vertex lists without a repeated closing vertex, px): measures, the even–odd ring
//! test, segments, convex hull and clipping, and the simplification and convex decomposition
//! that turn a fine outline into a few convex pieces. One concept per file; everything is
//! re-exported here.
//!
//! - [`area`]: signed area, centroid, second moment, bounds (with holes too).
//! - [`ring`]: the even–odd inside test and ring orientation.
//! - [`segment`]: closest points, distances, orientation and crossing predicates.
//! - [`hull`]: convex hull.
//! - [`clip`]: intersection of convex polygons.
//! - [`simplify`]: topology-preserving Douglas–Peucker of a polygon with holes.
//! - [`decompose`]: earcut triangles merged into convex pieces (Hertel–Mehlhorn).
//! - [`with_holes`]: a polygon with holes as a distance field (inside, closest, clearance).

pub mod area;
pub mod clip;
pub mod decompose;
pub mod hull;
pub mod ring;
pub mod segment;
pub mod simplify;
pub mod with_holes;

pub use area::{
    area_with_holes, bounds, centroid, centroid_with_holes, polar_moment_with_holes,
    polar_second_moment, signed_area,
};
pub use clip::{clip_convex, clip_convex_into};
pub use decompose::convex_pieces;
pub use hull::convex_hull;
pub use ring::{edges, point_in_polygon, point_in_ring, with_negative_area, with_positive_area};
pub use segment::{
    closest_on_segment, orient, segment_distance, segment_segment_distance,
    segment_segment_distance_hypot, segments_cross, segments_touch, turn_cosine, turn_sine,
};
pub use simplify::{douglas_peucker, douglas_peucker_anchored, simplify_ring, simplify_rings};
pub use with_holes::{Closest, Polygon};

/// Why a polygon could not be simplified or decomposed (the input was not a valid polygon
/// with holes).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Restoring vertices never made the simplified rings valid.
    #[error("simplification cannot resolve a self-intersection of the input outline")]
    Unresolvable,
    /// The triangulator rejected the input.
    #[error("earcut failed: {0}")]
    Earcut(String),
    /// The triangles do not tile the polygon.
    #[error("triangulation covers {tri_area_px2} px² of a {polygon_area_px2} px² polygon")]
    Triangulation {
        /// Area of the triangles, px².
        tri_area_px2: f64,
        /// Area of the polygon, px².
        polygon_area_px2: f64,
    },
    /// A merged piece came out non-convex.
    #[error("convex decomposition left a non-convex piece")]
    NonConvexPiece,
}
