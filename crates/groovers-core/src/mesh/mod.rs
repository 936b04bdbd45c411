//! Triangles of the meshes features are drawn on (docs/semantics.md "Meshes"): the built-ins' geometry
//! and UV layouts, written once here (the GPU renderer and the Python package take them from
//! here), and the per-vertex tangent frames of any triangle mesh.
//!
//! Texture space is in world units on every built-in: one texture unit is one world unit along
//! the surface where the parametrisation is uniform (everywhere on a box and a cylinder's side,
//! on a sphere's equator), so that a feature drawn there keeps its proportions.
//!
//! UV layouts (docs/scene-format.md "Mesh" says the same for users):
//! - **box** of size [X, Y, Z]: the four sides wrap around the z axis in one band,
//!   u ∈ [0, 2(X + Y)], v = z + Z/2 ∈ [0, Z]: the +x face (u along +y) from u = 0, then +y
//!   (u along −x) from Y, −x (u along −y) from X + Y, −y (u along +x) from X + 2Y, so that a
//!   groove at constant v rings the box without a break. Then the top (+z; u along +x, v along
//!   +y) over u ∈ [2X + 2Y, 3X + 2Y], v ∈ [0, Y], and the bottom (−z; u along +x, v along −y)
//!   over u ∈ [3X + 2Y, 4X + 2Y], v ∈ [0, Y]. Extent [4X + 2Y, max(Y, Z)].
//! - **sphere** of radius r: u = r·φ ∈ [0, 2πr] (longitude φ from +x towards +y), v = r·θ ∈
//!   [0, πr] (θ from the south pole, z = −r, to the north pole). Along v the mapping is
//!   uniform; along u it shrinks by sin θ towards the poles. Extent [2πr, πr].
//! - **cylinder** of radius r and height H: the side u = r·φ ∈ [0, 2πr], v = z + H/2 ∈ [0, H];
//!   the top cap (u along +x, v along +y) centred at (2πr + r, r), the bottom cap (u along +x,
//!   v along −y) centred at (2πr + 3r, r). Extent [2πr + 4r, max(H, 2r)].
//!
//! [`crate::scene::Mesh::uv_extent`] gives these extents (written there, so that the scene
//! model does not depend on this module). In every layout (u, v, outward normal) is
//! right-handed: ∂P/∂u × ∂P/∂v points out of the solid, as the plane's (+x, +y, +z) does, so a
//! groove (h < 0) cuts into the mesh.

mod builtin;
mod tangents;

pub use builtin::{Triangles, builtin_triangles};
pub use tangents::{TangentFrames, tangent_frames};
