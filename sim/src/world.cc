#include "heed/sim/world.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace heed::sim {

namespace {
std::string KindName(ObjectKind k) {
  switch (k) {
    case ObjectKind::kProp:
      return "prop";
    case ObjectKind::kPicture:
      return "picture";
    case ObjectKind::kDistractor:
      return "distractor";
  }
  return "?";
}
}  // namespace

int World::AddObject(const std::string& name, ObjectKind kind, std::vector<Mesh> meshes_O,
                     const Eigen::Isometry3d& X_WO) {
  if (name.empty())
    throw std::invalid_argument("World::AddObject: name: expected a non-empty name");
  if (meshes_O.empty())
    throw std::invalid_argument("World::AddObject('" + name +
                                "'): meshes_O: expected at least one mesh");
  if (objects_.size() + 1 >= kPersonInstanceBase)
    throw std::invalid_argument("World::AddObject: too many objects");
  Object o;
  o.id = static_cast<int>(objects_.size()) + 1;
  o.name = name;
  o.kind = kind;
  for (Mesh& m : meshes_O) o.meshes_O.push_back(std::make_shared<const Mesh>(std::move(m)));
  o.X_WO = X_WO;
  objects_.push_back(std::move(o));
  return objects_.back().id;
}

int World::AddBox(const std::string& name, ObjectKind kind, const Eigen::Vector3d& size_mm,
                  const Material& material, const Eigen::Isometry3d& X_WO, double uv_repeat_mm) {
  return AddObject(name, kind, {MakeBox(size_mm, material, uv_repeat_mm)}, X_WO);
}

int World::AddPicture(const std::string& name, Texture image_rgb, double width_mm, double height_mm,
                      const Eigen::Isometry3d& X_WO) {
  if (!image_rgb || image_rgb->empty() || image_rgb->type() != CV_8UC3)
    throw std::invalid_argument("World::AddPicture('" + name +
                                "'): image_rgb: expected a non-empty CV_8UC3 RGB image");
  Material m;
  m.base_colour_rgb = Eigen::Vector3f::Ones();
  m.texture_rgb = std::move(image_rgb);
  m.specular = 0.02f;
  return AddObject(name, ObjectKind::kPicture, {MakeQuad(width_mm, height_mm, m)}, X_WO);
}

int World::AddModel(const std::string& name, const std::string& path, const Eigen::Isometry3d& X_WO,
                    const ModelLoadOptions& options) {
  return AddObject(name, ObjectKind::kProp, LoadStaticModel(path, options), X_WO);
}

const World::Object& World::GetObject(int object_id) const {
  if (object_id < 1 || object_id > static_cast<int>(objects_.size()))
    throw std::out_of_range("World: object id " + std::to_string(object_id) + " does not exist");
  return objects_[object_id - 1];
}

void World::SetObjectPose(int object_id, const Eigen::Isometry3d& X_WO) {
  GetObject(object_id);
  objects_[object_id - 1].X_WO = X_WO;
}

void World::SetObjectVisible(int object_id, bool visible) {
  GetObject(object_id);
  objects_[object_id - 1].visible = visible;
}

int World::AddLight(const Light& light) {
  light.Validate();
  lights_.push_back([light](double) { return light; });
  return static_cast<int>(lights_.size()) - 1;
}

int World::AddLight(std::function<Light(double t_s)> light_at) {
  if (!light_at) throw std::invalid_argument("World::AddLight: light_at: expected a function");
  lights_.push_back(std::move(light_at));
  return static_cast<int>(lights_.size()) - 1;
}

int World::AddLightKeyframes(std::vector<LightKeyframe> keys) {
  if (keys.empty())
    throw std::invalid_argument("World::AddLightKeyframes: keyframes: expected at least one");
  for (size_t i = 0; i < keys.size(); ++i) {
    keys[i].light.Validate();
    if (!std::isfinite(keys[i].t_s) || (i > 0 && !(keys[i].t_s > keys[i - 1].t_s)))
      throw std::invalid_argument("World::AddLightKeyframes: keyframes[" + std::to_string(i) +
                                  "].t_s = " + std::to_string(keys[i].t_s) +
                                  ": expected finite, strictly increasing times");
    if (keys[i].light.kind != keys[0].light.kind)
      throw std::invalid_argument("World::AddLightKeyframes: keyframes[" + std::to_string(i) +
                                  "].light.kind: expected the same kind in every keyframe");
  }
  lights_.push_back([keys](double t) {
    if (t <= keys.front().t_s) return keys.front().light;
    if (t >= keys.back().t_s) return keys.back().light;
    size_t i = 1;
    while (keys[i].t_s < t) ++i;
    const Light &a = keys[i - 1].light, &b = keys[i].light;
    const double w = (t - keys[i - 1].t_s) / (keys[i].t_s - keys[i - 1].t_s);
    const float wf = static_cast<float>(w);
    Light l = a;
    l.position_W_mm = (1 - w) * a.position_W_mm + w * b.position_W_mm;
    l.direction_W = (1 - w) * a.direction_W + w * b.direction_W;
    if (l.direction_W.norm() < 1e-9) l.direction_W = b.direction_W;
    l.colour_rgb = (1 - wf) * a.colour_rgb + wf * b.colour_rgb;
    l.intensity = (1 - wf) * a.intensity + wf * b.intensity;
    l.range_mm = (1 - w) * a.range_mm + w * b.range_mm;
    return l;
  });
  return static_cast<int>(lights_.size()) - 1;
}

void World::SetAmbient(const Eigen::Vector3f& ambient_rgb) {
  ambient_ = [ambient_rgb](double) { return ambient_rgb; };
}

void World::SetAmbientOverTime(std::function<Eigen::Vector3f(double t_s)> ambient_at) {
  if (!ambient_at)
    throw std::invalid_argument("World::SetAmbientOverTime: ambient_at: expected a function");
  ambient_ = std::move(ambient_at);
}

Lighting World::LightingAt(double t_s) const {
  Lighting l;
  l.ambient_rgb = ambient_(t_s);
  for (const auto& f : lights_) l.lights.push_back(f(t_s));
  l.Validate();
  return l;
}

void World::AddPerson(int person_id, std::shared_ptr<const PersonModel> model,
                      const PersonState& state) {
  if (!model)
    throw std::invalid_argument("World::AddPerson(" + std::to_string(person_id) +
                                "): model: expected a person model, got null");
  if (person_index_.count(person_id))
    throw std::invalid_argument("World::AddPerson: person_id = " + std::to_string(person_id) +
                                ": expected a new id (already added)");
  Person p;
  p.id = person_id;
  const auto k = static_cast<std::uint32_t>(people_.size());
  p.body_instance_id = kPersonInstanceBase + 2 * k;
  p.head_instance_id = kPersonInstanceBase + 2 * k + 1;
  p.model = std::move(model);
  p.state = state;
  person_index_[person_id] = people_.size();
  people_.push_back(std::move(p));
}

World::Person& World::FindPerson(int person_id) {
  auto it = person_index_.find(person_id);
  if (it == person_index_.end())
    throw std::out_of_range("World: person id " + std::to_string(person_id) + " does not exist");
  return people_[it->second];
}

void World::SetPersonState(int person_id, const PersonState& state) {
  FindPerson(person_id).state = state;
}

const PersonState& World::GetPersonState(int person_id) const {
  return const_cast<World*>(this)->FindPerson(person_id).state;
}

std::string World::DescribeInstance(std::uint32_t id) const {
  if (id == 0) return "background";
  if (id < kPersonInstanceBase) {
    if (id > objects_.size()) return "unknown instance " + std::to_string(id);
    const Object& o = objects_[id - 1];
    return "object '" + o.name + "' (" + KindName(o.kind) + ")";
  }
  const std::uint32_t k = (id - kPersonInstanceBase) / 2;
  if (k >= people_.size()) return "unknown instance " + std::to_string(id);
  return "person " + std::to_string(people_[k].id) +
         ((id - kPersonInstanceBase) % 2 ? " head" : " body");
}

Eigen::Isometry3d PictureFacing(const Eigen::Vector3d& centre_W_mm,
                                const Eigen::Vector3d& normal_W) {
  if (!(normal_W.norm() > 1e-9) || !normal_W.allFinite() || !centre_W_mm.allFinite())
    throw std::invalid_argument("PictureFacing: normal_W: expected a finite non-zero direction");
  const Eigen::Vector3d x = normal_W.normalized();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ() - x.z() * x;
  if (z.norm() < 1e-6) z = Eigen::Vector3d::UnitX() - x.x() * x;  // facing straight up or down
  z.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = centre_W_mm;
  return X;
}

}  // namespace heed::sim
