// glint/scene_io/scene_desc.h — a scene file (Mitsuba 3 XML subset, docs/scene-format.md)
// parsed into plain descriptions. No loading happens here: meshes, textures and materials
// are built from these structs by the renderer.
#pragma once

#include <glint/core/math.h>
#include <glint/scene_io/mesh.h>
#include <glint/scene_io/snee_settings.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace glint {

// An RGB colour (<rgb>, or a grey <spectrum>); kept apart from points and vectors.
struct Rgb {
  glm::vec3 value{0.0f};
};

// A <texture type="bitmap">, by reference: the file is not opened by the parser.
struct TextureRef {
  std::string type = "bitmap";      // bitmap | checkerboard | mesh_attribute (vertex_color)
  std::string filename;             // bitmap: absolute path
  bool raw = false;                 // true: no sRGB decoding (normal maps)
  std::string filter_type = "bilinear";  // bilinear | nearest
  std::string wrap_mode = "repeat";      // repeat | mirror | clamp
  glm::vec3 color0{0.4f}, color1{0.2f};  // checkerboard (Mitsuba 3's defaults)
  glm::mat4 to_uv{1.0f};            // applied to (u, v, 0, 1) before the lookup
  std::string channel;              // bitmap (glint; Mitsuba 0.6's): "" all, or r|g|b|a as grey
  double scale = 1.0;               // mesh_attribute: the attribute's factor
};

// A nested BSDF: an index into SceneDesc::bsdfs.
struct BsdfRef {
  int index = -1;
};

// double, bool, int64, string, rgb, point/vector, texture, nested bsdf, transform.
using PropertyValue =
    std::variant<double, bool, int64_t, std::string, Rgb, glm::vec3, TextureRef, BsdfRef, glm::mat4>;

// Name -> typed value. Each entry remembers where it was written and whether a consumer
// asked for it, so leftovers can be reported as unknown parameters.
class Properties {
 public:
  struct Entry {
    PropertyValue value;
    std::string file;
    int line = 0;
    mutable bool queried = false;
  };

  // Throws glint::Error ("file:line: duplicate parameter 'x'") if the name is taken.
  void set(const std::string& name, PropertyValue value, const std::string& file, int line);
  bool has(const std::string& name) const { return m_entries.count(name) != 0; }
  // The entry, marked as queried, or nullptr.
  const Entry* find(const std::string& name) const;

  // Typed getters: the default if absent; glint::Error naming file:line on a wrong type.
  // get_float accepts an integer entry.
  double get_float(const std::string& name, double def) const;
  int64_t get_int(const std::string& name, int64_t def) const;
  bool get_bool(const std::string& name, bool def) const;
  std::string get_string(const std::string& name, const std::string& def) const;
  glm::vec3 get_rgb(const std::string& name, glm::vec3 def) const;
  glm::vec3 get_vec3(const std::string& name, glm::vec3 def) const;  // point or vector
  glm::mat4 get_transform(const std::string& name, const glm::mat4& def) const;

  // Names never queried, in name order.
  std::vector<std::string> unqueried() const;
  const std::map<std::string, Entry>& entries() const { return m_entries; }

 private:
  std::map<std::string, Entry> m_entries;
};

enum class FovAxis { X, Y, Diagonal, Smaller, Larger };
enum class FilterType { Box, Gaussian, Tent };
// The <sampler> types (transport/sampler.h; docs/scene-format.md, "Sampler"):
// Independent: PCG32 streams; Stratified: every dimension stratified per pixel (Mitsuba 3's
// `stratified`); Multijitter: correlated multi-jittered 2D dimensions (Mitsuba 3's
// `multijitter`); Orthogonal: orthogonal-array Latin hypercubes, strength 2 (Mitsuba 3's
// `orthogonal`); LowDiscrepancy: every dimension pair from Owen-scrambled Sobol points, padded
// (transport/owen_sobol.h) — Mitsuba's `ldsampler`, pbrt-v4's `paddedsobol`; ZSobol: one
// Owen-scrambled Sobol sequence over the film in Morton order (pbrt-v4's `zsobol`).
enum class SamplerType { Independent, Stratified, LowDiscrepancy, Multijitter, Orthogonal, ZSobol };

// The samples per pixel a sampler type takes when `requested` are asked for, as Mitsuba 3 and
// pbrt-v4 round them: stratified up to a square k²; multijitter up to nx × ny with
// ny = ⌊√n⌋, nx = ⌈n / ny⌉; orthogonal up to q² with q a prime or a power of two (Mitsuba:
// a prime); zsobol down to a power of two (pbrt-v4); the others as requested.
int64_t sampler_sample_count(SamplerType type, int64_t requested);
// The largest sample_count a sampler type accepts (0: no limit).
int64_t sampler_max_sample_count(SamplerType type);

struct SensorDesc {
  double fov = 39.5978;             // degrees, along fov_axis (Mitsuba's 50 mm default)
  FovAxis fov_axis = FovAxis::X;
  double near_clip = 1e-2;
  double far_clip = 1e4;
  glm::mat4 to_world{1.0f};         // camera to world; the camera looks along +z, x = left
  int width = 768;                  // film (hdrfilm)
  int height = 576;
  FilterType rfilter = FilterType::Gaussian;
  double rfilter_stddev = 0.5;      // gaussian only
  double rfilter_radius = 2.0;      // box: 0.5; gaussian: 4 stddev (Mitsuba's truncation); tent: radius (1)
  SamplerType sampler = SamplerType::Independent;
  int64_t sample_count = 4;         // as the sampler rounds it (sampler_sample_count)
  int64_t requested_sample_count = 4;  // as the scene gives it
  int64_t seed = 0;
  bool jitter = true;               // stratified, multijitter, orthogonal
};

struct IntegratorDesc {
  std::string type = "path";
  int64_t max_depth = -1;           // -1: unbounded
  int64_t rr_depth = 5;
  bool hide_emitters = false;
  SneeSettings snee;                // caustic NEE (snee_settings.h)
};

// A BSDF node. Nested BSDFs (twosided, normalmap, blendbsdf) are BsdfRef entries named
// "bsdf" and "bsdf_1", also listed in `children` in file order. Named IORs are stored as
// numbers, named conductors (material) as their name.
struct BsdfDesc {
  std::string type;                 // diffuse conductor roughconductor dielectric
                                    // roughdielectric plastic roughplastic thindielectric
                                    // blendbsdf twosided normalmap bumpmap mask glint
                                    // (principled is lowered onto these on reading)
  std::string id;                   // empty if anonymous
  Properties params;
  std::vector<int> children;
  std::string file;
  int line = 0;
};

enum class EmitterType { Point, Spot, Area, Directional, Envmap, Constant };

struct EmitterDesc {
  EmitterType type = EmitterType::Point;
  glm::vec3 intensity{1.0f};        // point, spot (W/sr)
  glm::vec3 radiance{1.0f};         // area, constant
  glm::vec3 irradiance{1.0f};       // directional
  glm::vec3 position{0.0f};         // point: to_world applied to the origin
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  // directional: world direction of travel
  double cutoff_angle = 20.0;       // spot, degrees
  double beam_width = 15.0;         // spot, degrees (default 3/4 of cutoff_angle)
  std::string filename;             // envmap: absolute path to a lat-long image
  double scale = 1.0;               // envmap
  glm::mat4 to_world{1.0f};
  std::string file;
  int line = 0;
};

// Gltf: a glTF asset, expanded into Mesh shapes (preloaded meshes) by expand_gltf_shapes.
enum class ShapeType { Obj, Ply, Serialized, Gltf, Mesh, Rectangle, Cube, Sphere, Disk, Cylinder, Waves, Lathe };

// `waves` (glint): a procedural water surface over [-1,1]² (render/shapes.h, make_waves).
struct WavesDesc {
  int resolution = 246;             // vertices per side: 2 (resolution - 1)² triangles
  double wavelength = 0.25;         // centre of the wavelengths, object units
  double slope = 0.1;               // RMS of |grad z| over the square
  int count = 16;                   // number of sinusoids ("waves")
  int64_t seed = 1;
};

// `lathe` (glint): a surface of revolution about +z (render/shapes.h, make_lathe).
struct LatheDesc {
  std::vector<glm::dvec2> profile;  // (r, z) control points, r >= 0
  int segments = 128;               // around the axis
  int subdivisions = 8;             // spline samples per profile segment
};

struct ShapeDesc {
  ShapeType type = ShapeType::Rectangle;
  std::string id;
  std::string filename;             // obj, ply, serialized: absolute path
  int shape_index = 0;              // serialized: which shape of the file
  bool glints = false;              // gltf: normal-mapped metals become glint BSDFs
  std::shared_ptr<const TriangleMesh> mesh;  // Mesh: the world-space mesh
  glm::mat4 to_world{1.0f};
  bool flip_normals = false;
  bool face_normals = false;        // obj, ply: ignore the file's normals
  bool caustics = true;             // a caster mesh casts caustics by caustic NEE
  bool smooth_normals = false;      // obj, ply (glint): compute normals when the file has none
  bool load_materials = false;      // obj without a bsdf: its .mtl materials (expand_obj_materials)
  glm::vec3 centre{0.0f};           // sphere
  double radius = 1.0;              // sphere, cylinder
  glm::vec3 p0{0.0f};               // cylinder: the axis from p0 to p1
  glm::vec3 p1{0.0f, 0.0f, 1.0f};
  WavesDesc waves;                  // waves
  LatheDesc lathe;                  // lathe
  int bsdf = -1;                    // index into SceneDesc::bsdfs; -1: default diffuse
  std::optional<EmitterDesc> emitter;  // area emitter
  std::string file;
  int line = 0;
};

struct SceneDesc {
  std::string source;               // the top-level file (or "<string>")
  bool has_sensor = false;
  SensorDesc sensor;
  IntegratorDesc integrator;
  std::vector<ShapeDesc> shapes;
  std::vector<BsdfDesc> bsdfs;      // every bsdf, top-level or inline
  std::vector<EmitterDesc> emitters;  // not area emitters: those sit on their shape
  // "file:line: text" for what reading the scene changed (a Mitsuba 0.6 plugin mapped onto
  // glint's, a parameter without effect dropped): for the user to see.
  std::vector<std::string> notes;
};

// Parses a scene file. `defines` (-D name=value) override the file's <default> values.
// Throws glint::Error "file:line: message" on any error.
SceneDesc parse_scene_file(const std::string& path,
                           const std::map<std::string, std::string>& defines = {});
// The same from memory; relative paths resolve against base_dir. Messages name `name`.
SceneDesc parse_scene_string(const std::string& xml, const std::string& base_dir,
                             const std::map<std::string, std::string>& defines = {},
                             const std::string& name = "<string>");

// Mitsuba's named IORs ("bk7", "water", ...), or nullopt.
std::optional<double> lookup_ior(const std::string& name);
// True for the conductor names Mitsuba documents ("Au", "Cu_palik", "none", ...).
bool is_known_conductor(const std::string& name);
// Those names, in Mitsuba's documentation order.
const std::vector<std::string>& mitsuba_conductor_names();

}  // namespace glint
