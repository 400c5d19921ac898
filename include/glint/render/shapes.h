// glint/render/shapes.h — Mitsuba 3's analytic shapes as triangle meshes (tessellated).
//
// Every shape is built in object space, then to_world is applied as by load_mesh
// (transform_mesh): positions by to_world, normals by its inverse transpose, winding
// reversed for a mirroring to_world. flip_normals negates the normals and reverses the
// winding. Triangles are counter-clockwise seen from the side the normals point to, and all
// vertices lie on the exact surface (so tessellated areas fall slightly short).
#pragma once

#include <glint/core/math.h>
#include <glint/scene_io/mesh.h>
#include <glint/scene_io/scene_desc.h>

namespace glint {

// [-1,1]² in the z = 0 plane, normal +z, 2 triangles. uv = ((x + 1) / 2, (y + 1) / 2), as
// Mitsuba 3's rectangle: uv (0,0) at (-1,-1), u along +x, v along +y. Area 4.
TriangleMesh make_rectangle(const glm::mat4& to_world = glm::mat4(1.0f), bool flip_normals = false);

// [-1,1]³, 24 vertices (4 per face) with the face normals, 12 triangles. Each face maps to
// [0,1]²: seen from outside, a face with normal n has u along s and v along t where
// (s, t, n) is right-handed — +x: (y, z), -x: (z, y), +y: (z, x), -y: (x, z), +z: (x, y)
// (the rectangle's layout), -z: (y, x). Mitsuba 3's cube assigns other, mirrored per-face
// uvs (dp/du × dp/dv = -n); ours keep dp/du × dp/dv = +n like the rectangle. Area 24.
TriangleMesh make_cube(const glm::mat4& to_world = glm::mat4(1.0f), bool flip_normals = false);

// A UV sphere: `subdivisions` bands in θ (≥ 2) and 2·subdivisions in φ, vertices on the
// sphere with analytic normals. Object-to-world is to_world · translate(centre) ·
// scale(radius), as in Mitsuba 3. uv as Mitsuba 3's sphere: u = φ / 2π with φ = atan2(y, x)
// in [0, 2π), v = θ / π with θ measured from +z (v = 0 at the +z pole); the seam at φ = 0
// has duplicated vertices (u = 0 and u = 1), each pole one vertex per band triangle.
// As in Mitsuba 3, dp/du × dp/dv points inwards here (u along φ, v along θ).
// The area falls short of 4πr² by a fraction ≈ (5/24)(π/n)², below (π/n)²/4 for all n
// (n = subdivisions; 0.2 % at n = 32).
TriangleMesh make_sphere(const glm::vec3& centre = glm::vec3(0.0f), float radius = 1.0f,
                         const glm::mat4& to_world = glm::mat4(1.0f), int subdivisions = 32,
                         bool flip_normals = false);

// The unit disk in the z = 0 plane, normal +z, as a fan of `segments` (≥ 3) triangles.
// uv polar as in Mitsuba 3's disk: u = r, v = φ / 2π with φ = atan2(y, x) in [0, 2π)
// (seam at +x duplicated; the centre has one vertex per triangle, at its mid angle).
// Area (N/2)·sin(2π/N) for N segments: short of π by a fraction ≈ (2π/N)²/6.
TriangleMesh make_disk(const glm::mat4& to_world = glm::mat4(1.0f), int segments = 64,
                       bool flip_normals = false);

// Mitsuba 3's cylinder: the open tube (no caps) of `radius` about the axis from p0 to p1.
// Object-to-world is to_world · translate(p0) · frame(p1 − p0) · scale(r, r, |p1 − p0|), as
// in Mitsuba 3 (the frame is Frame::from_normal, Duff et al.'s basis, as Mitsuba's). `segments`
// (≥ 3) around, `rings` (≥ 1) along; rings = 0 takes enough rings for quads about as long as
// wide. Analytic normals, pointing away from the axis. uv as Mitsuba 3's: u = φ / 2π, v = the
// position along the axis in [0, 1] (seam at φ = 0 duplicated); dp/du × dp/dv points
// outwards. Area N·sin(π/N)/π of 2πrh for N segments: short by a fraction ≈ (π/N)²/6.
TriangleMesh make_cylinder(glm::vec3 p0 = glm::vec3(0.0f), glm::vec3 p1 = glm::vec3(0.0f, 0.0f, 1.0f),
                           float radius = 1.0f, const glm::mat4& to_world = glm::mat4(1.0f),
                           int segments = 128, int rings = 0, bool flip_normals = false);

// glint's water surface: the height field z(x, y) = Σ a_k sin(k_k · (x, y) + φ_k) over
// [-1,1]², `count` sinusoids with directions uniform in angle, wavelengths 2π/|k_k|
// log-stratified over the two octaves [wavelength/2, 2·wavelength] and uniform phases, all
// drawn from PCG32(seed). Every wave has the same steepness a_k·|k_k|, scaled so that the RMS
// of |∇z| over the square is exactly `slope` (the mean of |∇z|² over [-1,1]² in closed form).
// A grid of resolution² vertices (2 (resolution − 1)² triangles) on the surface, normals from
// the analytic gradient, uv as the rectangle's. The surface does not depend on resolution.
// Lengths are in object units: a uniform to_world scale keeps the slopes, others change them.
TriangleMesh make_waves(const WavesDesc& waves = {}, const glm::mat4& to_world = glm::mat4(1.0f),
                        bool flip_normals = false);

// glint's surface of revolution about +z: the profile's (r, z) points joined by a
// centripetal Catmull–Rom spline (Yuksel et al. 2011; the end segments continue straight to
// mirrored points), `subdivisions` samples per segment (r clamped at 0), swept in `segments`
// steps. Open wherever the profile does not reach the axis. The normal is the profile's
// tangent (dr, dz) turned clockwise, (dz, −dr), swept about the axis: outwards for a profile
// written from the bottom up (or along a base from the axis outwards); triangles are
// counter-clockwise seen from that side. A sample on the axis has one vertex per triangle, as
// the sphere's poles. uv: u = φ / 2π, v = arc length along the sampled profile over its total.
TriangleMesh make_lathe(const LatheDesc& lathe, const glm::mat4& to_world = glm::mat4(1.0f),
                        bool flip_normals = false);

}  // namespace glint
