// The built-in operations on whole regions: add a primitive, import a mesh, and edit a
// region's material, flags, name and placement.

#include <Eigen/Geometry>
#include <map>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "cutaway/hash.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"
#include "cutaway/model/region_operations.h"

namespace cutaway::model {

namespace {

using geometry::Mesh;

// Default region colors, picked in turn so that neighbouring regions differ.
Color paletteColor(std::size_t i) {
  static const Color palette[] = {{0.90f, 0.55f, 0.45f, 1}, {0.45f, 0.65f, 0.90f, 1}, {0.55f, 0.80f, 0.45f, 1},
                                  {0.95f, 0.80f, 0.40f, 1}, {0.75f, 0.55f, 0.85f, 1}, {0.45f, 0.80f, 0.78f, 1}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

void addSurfaceRegion(Model& model, const Params& p, Mesh mesh, const std::string& defaultName) {
  Region r;
  r.name = p.string("name", model.uniqueName(defaultName));
  r.material.color = p.color("color", paletteColor(model.size()));
  r.visible = p.boolean("visible", true);
  r.hollowWhenCut = p.boolean("hollow_when_cut", false);
  if (mesh.normals.empty()) mesh.computeNormals();
  r.surface = std::make_shared<const Mesh>(std::move(mesh));
  model.add(std::move(r));
}

void addPrimitive(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const std::string shape = p.string("shape");
  const int segments = p.integer("segments", 64, 3, 4096);
  Mesh mesh;
  if (shape == "sphere") {
    mesh = geometry::makeUvSphere(p.number("radius", 1.0, 1e-9, 1e9), segments, p.integer("rings", segments / 2, 2, 4096));
  } else if (shape == "torus") {
    double R = p.number("major_radius", 1.0, 1e-9, 1e9);
    double r = p.number("minor_radius", 0.35, 1e-9, 1e9);
    if (r >= R) throw Error(ErrorCode::InvalidArgument, "parameter 'minor_radius' must be less than 'major_radius'");
    mesh = geometry::makeTorus(R, r, segments, p.integer("minor_segments", segments / 2, 3, 4096));
  } else if (shape == "box") {
    mesh = geometry::makeBox(p.vec3("size", Vec3(1, 1, 1)));
  } else if (shape == "cylinder") {
    mesh = geometry::makeCylinder(p.number("radius", 0.5, 1e-9, 1e9), p.number("height", 1.0, 1e-9, 1e9), segments);
  } else {
    throw Error(ErrorCode::InvalidArgument,
                "parameter 'shape' must be one of sphere, torus, box, cylinder; got '" + shape + "'");
  }
  mesh.transform(Mat3::Identity(), p.vec3("center", Vec3::Zero()));
  addSurfaceRegion(model, p, std::move(mesh), shape);
}

void importMesh(Model& model, const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  const std::filesystem::path path = inputFile(op, ctx);
  io::MeshScene scene = io::loadMeshScene(path);
  if (scene.mesh.empty()) throw Error(ErrorCode::FileFormat, "'" + path.string() + "' holds no triangles");
  addSurfaceRegion(model, p, std::move(scene.mesh), path.stem().string());
  // The file's own materials (a glb's colors and textures), unless the operation names a color.
  if (!p.has("color")) {
    const std::string added = model.regions().back().name;
    applyFileMaterials(model.region(added), scene.materials);
  }
}

void setMaterial(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  Region& r = model.region(p.string("region"));
  r.material.color = p.color("color", r.material.color);
  r.material.texture = p.string("texture", r.material.texture);
}

void setFlags(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  Region& r = model.region(p.string("region"));
  r.visible = p.boolean("visible", r.visible);
  r.deactivated = p.boolean("deactivated", r.deactivated);
  r.hollowWhenCut = p.boolean("hollow_when_cut", r.hollowWhenCut);
}

void renameRegion(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const std::string from = p.string("region"), to = p.string("name");
  if (to.find_first_not_of(" \t\r\n") == std::string::npos) throw Error(ErrorCode::InvalidArgument, "parameter 'name' must not be empty, got '" + to + "'");
  if (from != to && model.find(to)) throw Error(ErrorCode::InvalidArgument, "a region named '" + to + "' already exists");
  model.region(from).name = to;
}

void removeRegion(Model& model, const Operation& op, const OperationContext&) {
  model.remove(Params(op.params).string("region"));
}

void transformRegion(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  Region& r = model.region(p.string("region"));
  Vec3 scale = Vec3::Ones();
  if (p.has("scale")) {
    if (op.params.at("scale").is_number()) scale = Vec3::Constant(p.requiredNumber("scale", 1e-9, 1e9));
    else scale = p.vec3("scale");
    if ((scale.array() == 0).any()) throw Error(ErrorCode::InvalidArgument, "parameter 'scale' must not be zero");
  }
  const Vec3 deg = p.vec3("rotate_deg", Vec3::Zero());
  const Vec3 t = p.vec3("translate", Vec3::Zero());
  const Vec3 rad = deg * (M_PI / 180.0);
  // Rotations apply about x, then y, then z, after scaling.
  Mat3 m = (Eigen::AngleAxisd(rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rad.y(), Vec3::UnitY()) *
            Eigen::AngleAxisd(rad.x(), Vec3::UnitX()))
               .toRotationMatrix() *
           scale.asDiagonal();
  if (r.volume) {
    const bool uniform = scale.x() == scale.y() && scale.y() == scale.z() && scale.x() > 0;
    if (deg != Vec3::Zero() || !uniform)
      throw Error(ErrorCode::Unsupported, "region '" + r.name + "' has a volume; only translation and positive uniform scale apply to it");
    volume::GridTransform gt = r.volume->transform();
    gt.origin = scale.x() * gt.origin + t;
    gt.voxelSize *= scale.x();
    r.volume->setTransform(gt);
  }
  if (r.surface) {
    Mesh mesh = *r.surface;
    mesh.transform(m, t);
    r.surface = std::make_shared<const Mesh>(std::move(mesh));
  }
}

}  // namespace

void applyFileMaterials(Region& region, const std::vector<io::GroupMaterial>& materials) {
  if (materials.empty()) return;
  region.material.color = materials.front().color;
  region.groupColors.clear();
  region.groupTextures.clear();
  if (materials.size() > 1 || (region.surface && !region.surface->groups.empty()))
    for (const auto& m : materials) region.groupColors.push_back(m.color);
  for (std::size_t g = 0; g < materials.size(); ++g)
    if (materials[g].texture && region.surface && region.surface->uvs.size() == region.surface->positions.size()) {
      GroupTexture t;
      t.group = std::uint32_t(g);
      t.image = materials[g].texture;
      t.meshUvs = true;
      region.groupTextures.push_back(std::move(t));
    }
}

void registerRegionOperations() {
  registerOperation("add_primitive", addPrimitive);
  registerOperation("import_mesh", importMesh);
  registerOperation("set_material", setMaterial);
  registerOperation("set_flags", setFlags);
  registerOperation("rename_region", renameRegion);
  registerOperation("remove_region", removeRegion);
  registerOperation("transform_region", transformRegion);
}

}  // namespace cutaway::model
