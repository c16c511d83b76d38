// The demo-level library (demo.hpp): models with their materials, scenes in units, and the
// renderer, each converting once to the fixed-point pipeline underneath.
#include "mode13/demo.hpp"

#include <stdexcept>
#include <string>

#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {

struct Model::Data {
  Mesh mesh;
  std::vector<MaterialRamp> materials;
  Warnings warnings;
};

namespace {

// What every model holds, made from a mesh as loaded.
std::shared_ptr<Model::Data> make_data(MeshData& data, const Palette& palette, const ModelOptions& options);

}  // namespace

Model::Model(MeshData data, const Palette& palette, const ModelOptions& options)
    : data_(make_data(data, palette, options)) {}

namespace {

std::shared_ptr<Model::Data> make_data(MeshData& data, const Palette& palette, const ModelOptions& options) {
  auto d = std::make_shared<Model::Data>();
  if (options.fit) fit_unit(data);
  d->materials = assign_ramps(data, palette, options.choices, !options.materials);
  d->mesh = prepare_mesh(data, {.vertex_normals = options.vertex_normals});
  return d;
}

}  // namespace

const Mesh& Model::mesh() const {
  if (!data_) throw std::logic_error("Model::mesh: an empty model (load_mesh or shape_model makes one)");
  return data_->mesh;
}

const std::vector<MaterialRamp>& Model::materials() const {
  static const std::vector<MaterialRamp> none;
  return data_ ? data_->materials : none;
}

const Warnings& Model::warnings() const {
  static const Warnings none;
  return data_ ? data_->warnings : none;
}

Model load_mesh(const std::string& path, const Palette& palette, const ModelOptions& options) {
  Warnings warnings;
  MeshData data = load_obj(path, warnings);
  std::shared_ptr<Model::Data> d = make_data(data, palette, options);
  d->warnings = std::move(warnings);
  return Model(std::move(d));
}

Model shape_model(std::string_view name, const ModelOptions& options) {
  ModelOptions as_given = options;
  as_given.fit = false;  // built-in shapes keep their stated size (shapes.hpp)
  return Model(builtin_shape(name), default_palette(), as_given);
}

SceneLight sun(double x, double y, double z) {
  unit_direction(x, y, z, "sun");  // refused now rather than at the first frame
  SceneLight light;
  light.kind = LightKind::Sun;
  light.direction[0] = x;
  light.direction[1] = y;
  light.direction[2] = z;
  return light;
}

SceneLight point_light(Position place) {
  to_fixed(place, "point_light");
  SceneLight light;
  light.kind = LightKind::Point;
  light.place = place;
  return light;
}

Object& Scene::add(Model model, Position place) {
  Object object;
  object.model = std::move(model);
  object.place = place;
  return objects.emplace_back(std::move(object));
}

DrawParams draw_params(const Scene& scene, size_t index, const Quality& quality) {
  const std::string at = "object " + std::to_string(index);
  if (index >= scene.objects.size())
    throw std::invalid_argument(at + ": the scene has " + std::to_string(scene.objects.size()) +
                                " objects");
  const Object& o = scene.objects[index];
  if (o.model.empty()) throw std::invalid_argument(at + ": no model (load_mesh or shape_model)");
  DrawParams p;
  p.quality = quality;
  p.yaw = to_angle(o.yaw);
  p.pitch = to_angle(o.pitch);
  p.roll = to_angle(o.roll);
  p.position = to_fixed(o.place, (at + " place").c_str());
  p.shading = o.shading;
  p.ambient = scene.ambient;
  p.ramp = o.ramp;
  p.light.kind = scene.light.kind;
  if (scene.light.kind == LightKind::Sun) {
    const double* d = scene.light.direction;
    p.light.direction = unit_direction(d[0], d[1], d[2], "the scene's sun");
  } else {
    p.light.position = to_fixed(scene.light.place, "the scene's point light");
  }
  return p;
}

Renderer::Renderer() : frame_(std::make_unique<Frame>()), depth_(std::make_unique<DepthBuffer>()) {}

const Frame& Renderer::draw(const Scene& scene) {
  if (scene.background < 0 || scene.background > 255)
    throw std::invalid_argument("Scene: background " + std::to_string(scene.background) +
                                " is outside 0..255 (a palette index)");
  items_.clear();
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    DrawParams params = draw_params(scene, k, quality);
    SceneItem item{&scene.objects[k].model.mesh(), params};
    try {
      check_draw_params(*item.mesh, item.params);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("object " + std::to_string(k) + ": " + e.what());
    }
    items_.push_back(item);
  }
  stats_ = render_scene(items_, static_cast<uint8_t>(scene.background), *frame_, *depth_, work_, skips);
  return *frame_;
}

}  // namespace mode13
