#include "pls4d/synth/scene.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace pls4d::synth {
namespace {

constexpr double kPi = 3.141592653589793;
using Shape = Primitive::Shape;

// Raw SemanticKITTI ids (config/semantic-kitti.yaml).
enum Raw : std::uint32_t {
  kCar = 10, kBicycle = 11, kMotorcycle = 15, kTruck = 18, kOtherVehicle = 20, kPerson = 30,
  kBicyclist = 31, kMotorcyclist = 32, kBuilding = 50, kFence = 51, kVegetation = 70, kTrunk = 71,
  kPole = 80, kSign = 81, kMovingCar = 252, kMovingBicyclist = 253, kMovingPerson = 254,
  kMovingMotorcyclist = 255, kMovingTruck = 258, kMovingOther = 259,
};

std::uint32_t movingVariant(std::uint32_t raw) {
  switch (raw) {
    case kCar: return kMovingCar;
    case kBicyclist: return kMovingBicyclist;
    case kPerson: return kMovingPerson;
    case kMotorcyclist: return kMovingMotorcyclist;
    case kTruck: return kMovingTruck;
    case kOtherVehicle: return kMovingOther;
    default: return raw;
  }
}

struct Footprint {
  Eigen::Vector2d c;
  double yaw, hx, hy;
  bool contains(const Eigen::Vector2d& p, double margin) const {
    const Eigen::Vector2d r = p - c;
    const double x = std::cos(yaw) * r.x() + std::sin(yaw) * r.y();
    const double y = -std::sin(yaw) * r.x() + std::cos(yaw) * r.y();
    return std::abs(x) < hx + margin && std::abs(y) < hy + margin;
  }
};

// Lanes shared by movers (and the ego), for the no-overtaking-through-each-other check.
struct LaneUser {
  int lane;
  double s0, velocity, half_length;
};

class Builder {
 public:
  Builder(const SynthOptions& o, double duration, Rng& rng) : o_(o), duration_(duration), rng_(rng) {}

  Scene build() {
    Scene scene;
    scene.ego_speed = o_.ego.speed;
    scene.ego_lateral = o_.ego.lane_offset;
    scene.sensor_height = o_.sensor.height;
    scene.road = std::make_unique<Road>(o_.road, o_.ego.speed * duration_, rng_);
    road_ = scene.road.get();
    scene_ = &scene;
    lanes_.push_back({0, 0.0, o_.ego.speed, 2.4});  // the ego vehicle
    const double s_len = road_->endS() - road_->beginS();
    for (double s = road_->beginS(); s + 1.0 < road_->endS(); s += o_.road.stretch_length) {
      const double e = std::min(s + o_.road.stretch_length, road_->endS());
      for (int side : {1, -1}) stretch(s, e, side);
    }
    const double per100 = s_len / 100.0;
    const auto& b = o_.objects;
    scatter(b.trees_per_100m * per100, [&](double s, int side) { tree(s, side); });
    scatter(b.bushes_per_100m * per100, [&](double s, int side) { bush(s, side); });
    scatter(b.poles_per_100m * per100, [&](double s, int side) { pole(s, side, false); });
    scatter(b.signs_per_100m * per100, [&](double s, int side) { pole(s, side, true); });
    scatter(b.parked_bicycles_per_100m * per100, [&](double s, int side) { onSidewalk(s, side, kBicycle); });
    scatter(b.parked_motorcycles_per_100m * per100, [&](double s, int side) { onSidewalk(s, side, kMotorcycle); });
    scatter(b.standing_persons_per_100m * per100, [&](double s, int side) { onSidewalk(s, side, kPerson); });
    movers(b.moving_cars_per_100m * per100, kCar, 6.0, 14.0);
    movers(b.moving_trucks_per_100m * per100, kTruck, 5.0, 11.0);
    movers(b.moving_other_vehicles_per_100m * per100, kOtherVehicle, 5.0, 12.0);
    movers(b.bicyclists_per_100m * per100, kBicyclist, 3.0, 6.5);
    movers(b.motorcyclists_per_100m * per100, kMotorcyclist, 7.0, 14.0);
    movers(b.walking_persons_per_100m * per100, kPerson, 0.8, 1.7);
    return scene;
  }

 private:
  // ---- things -------------------------------------------------------------------------------
  std::int32_t newObject(std::uint32_t raw, bool moving) {
    const auto index = static_cast<std::int32_t>(scene_->objects.size());
    scene_->objects.push_back({static_cast<std::uint32_t>(index + 1), moving ? movingVariant(raw) : raw, moving});
    return index;
  }

  float remission(std::uint32_t raw) {
    const auto it = o_.remission.find(raw);
    const double mean = it == o_.remission.end() ? 0.3 : it->second;
    const double spread = o_.remission_instance_spread;
    return static_cast<float>(std::clamp(mean + rng_.uniform(-spread, spread), 0.02, 1.0));
  }

  static Primitive part(Shape shape, double x, double y, double z, double hx, double hy, double hz,
                        std::uint32_t label, float rem, std::int32_t object) {
    Primitive p;
    p.shape = shape;
    p.center = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    p.half = Eigen::Vector3f(static_cast<float>(hx), static_cast<float>(hy), static_cast<float>(hz));
    p.label = label;
    p.remission = rem;
    p.object = object;
    return p;
  }

  void rider(std::vector<Primitive>& parts, double seat, std::uint32_t label, float rem, std::int32_t obj) {
    parts.push_back(part(Shape::kEllipsoid, -0.1, 0, seat + 0.32, 0.22, 0.2, 0.34, label, rem, obj));
    parts.push_back(part(Shape::kEllipsoid, -0.05, 0, seat + 0.78, 0.11, 0.1, 0.12, label, rem, obj));
  }

  // Parts of a thing in its own frame (x forward); `half_length` gets its half length.
  std::vector<Primitive> thing(std::uint32_t raw, bool moving, double& half_length) {
    const std::int32_t obj = newObject(raw, moving);
    const auto& info = scene_->objects[static_cast<std::size_t>(obj)];
    const std::uint32_t label = (info.instance << 16) | info.semantic;
    const float rem = remission(info.semantic);
    std::vector<Primitive> parts;
    switch (raw) {
      case kCar: {
        const double l = rng_.uniform(3.9, 4.9), w = rng_.uniform(1.7, 1.95), h = rng_.uniform(1.4, 1.65);
        parts.push_back(part(Shape::kBox, 0, 0, 0.2 + 0.25 * h, l / 2, w / 2, 0.25 * h, label, rem, obj));
        // Cabin: from the top of the body to the roof, narrower and shorter.
        parts.push_back(part(Shape::kBox, -0.05 * l, 0, 0.1 + 0.75 * h, 0.28 * l, 0.45 * w, 0.25 * h - 0.1, label, rem, obj));
        half_length = l / 2;
        break;
      }
      case kTruck: {
        const double l = rng_.uniform(7.0, 10.0), h = rng_.uniform(3.2, 3.8);
        parts.push_back(part(Shape::kBox, l / 2 - 1.1, 0, 0.4 + 1.3, 1.1, 1.2, 1.3, label, rem, obj));
        parts.push_back(part(Shape::kBox, -1.25, 0, 0.6 + 0.5 * (h - 0.6), l / 2 - 1.25, 1.25, 0.5 * (h - 0.6), label,
                             rem, obj));
        half_length = l / 2;
        break;
      }
      case kOtherVehicle: {  // vans, buses, trams
        const double l = rng_.uniform(5.0, 12.0), h = rng_.uniform(2.4, 3.2);
        parts.push_back(part(Shape::kBox, 0, 0, 0.3 + 0.5 * (h - 0.3), l / 2, rng_.uniform(1.05, 1.25), 0.5 * (h - 0.3),
                             label, rem, obj));
        half_length = l / 2;
        break;
      }
      case kPerson: {
        const double h = rng_.uniform(1.55, 1.95);
        parts.push_back(part(Shape::kEllipsoid, 0, 0, 0.25 * h, 0.14, 0.2, 0.25 * h, label, rem, obj));
        parts.push_back(part(Shape::kEllipsoid, 0, 0, 0.66 * h, 0.15, 0.24, 0.2 * h, label, rem, obj));
        parts.push_back(part(Shape::kEllipsoid, 0, 0, h - 0.11, 0.1, 0.09, 0.11, label, rem, obj));
        half_length = 0.3;
        break;
      }
      case kBicycle:
      case kBicyclist: {
        parts.push_back(part(Shape::kBox, 0, 0, 0.5, 0.87, 0.06, 0.5, label, rem, obj));
        if (raw == kBicyclist) rider(parts, 0.95, label, rem, obj);
        half_length = 0.9;
        break;
      }
      case kMotorcycle:
      case kMotorcyclist: {
        parts.push_back(part(Shape::kBox, 0, 0, 0.55, 1.05, 0.3, 0.5, label, rem, obj));
        if (raw == kMotorcyclist) rider(parts, 0.85, label, rem, obj);
        half_length = 1.1;
        break;
      }
      default: break;
    }
    return parts;
  }

  void placeStatic(const std::vector<Primitive>& parts, const Eigen::Vector2d& at, double yaw) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (Primitive p : parts) {
      const Eigen::Vector3f local = p.center;
      p.center = Eigen::Vector3f(static_cast<float>(at.x() + c * local.x() - s * local.y()),
                                 static_cast<float>(at.y() + s * local.x() + c * local.y()), local.z());
      p.yaw += static_cast<float>(yaw);
      scene_->statics.push_back(p);
    }
  }

  void stuff(Shape shape, const Eigen::Vector2d& at, double z, double yaw, double hx, double hy, double hz,
             std::uint32_t raw, float rem) {
    Primitive p = part(shape, at.x(), at.y(), z, hx, hy, hz, raw, rem, -1);
    p.yaw = static_cast<float>(yaw);
    scene_->statics.push_back(p);
  }

  // ---- layout -------------------------------------------------------------------------------
  bool groundIs(const Eigen::Vector2d& p, std::initializer_list<std::uint8_t> allowed) const {
    const auto g = road_->groundClass(p.x(), p.y());
    return std::find(allowed.begin(), allowed.end(), g) != allowed.end();
  }
  bool freeTerrain(const Eigen::Vector2d& p, double margin) const {
    if (!groundIs(p, {Road::kTerrain})) return false;
    for (const auto& f : buildings_)
      if (f.contains(p, margin)) return false;
    return true;
  }
  double sidewalkOuter() const { return road_->kerbOffset() + o_.road.sidewalk_width; }

  // A second row of buildings 20-40 m behind the sidewalk: upper beams find walls, as in a town.
  void backgroundBuilding(double s_a, double s_b, int side) {
    const double length = (s_b - s_a) * rng_.uniform(0.5, 0.95), depth = rng_.uniform(10.0, 20.0);
    const double height = rng_.uniform(6.0, 20.0), setback = rng_.uniform(20.0, 40.0);
    const RoadFrame f = road_->frameAt(0.5 * (s_a + s_b));
    const Eigen::Vector2d c = f.at(side * (sidewalkOuter() + setback + depth / 2));
    for (double u = -1; u <= 1; u += 0.5)
      for (double v = -1; v <= 1; v += 0.5)
        if (!freeTerrain(c + u * length / 2 * f.tangent + v * depth / 2 * f.normal, 1.0)) return;
    buildings_.push_back({c, f.heading, length / 2, depth / 2});
    stuff(Shape::kBox, c, height / 2, f.heading, length / 2, depth / 2, height / 2, kBuilding, remission(kBuilding));
  }

  void stretch(double s_a, double s_b, int side) {
    if (rng_.bernoulli(o_.objects.building_probability)) backgroundBuilding(s_a, s_b, side);
    const auto& layout = road_->layout(0.5 * (s_a + s_b), side);
    const double outer = sidewalkOuter();
    // Parallel parking in the strip.
    if (layout.parking) {
      for (double s = s_a + 3.5; s + 3.0 < s_b; s += rng_.uniform(5.8, 7.0)) {
        if (!rng_.bernoulli(o_.objects.parked_car_fill)) continue;
        const RoadFrame f = road_->frameAt(s);
        const Eigen::Vector2d at = f.at(side * (o_.road.lane_width + 0.5 * o_.road.parking_width));
        if (!groundIs(at, {Road::kParking})) continue;
        parkedVehicle(at, f.heading + (rng_.bernoulli(0.2) ? kPi : 0.0), s);
      }
    }
    // Perpendicular parking in a lot: two rows.
    if (layout.parking_lot) {
      for (double row : {outer + 3.0, outer + o_.road.parking_lot_depth - 3.0}) {
        for (double s = s_a + 2.0; s + 2.0 < s_b; s += 2.8) {
          if (!rng_.bernoulli(o_.objects.parked_car_fill)) continue;
          const RoadFrame f = road_->frameAt(s);
          const Eigen::Vector2d at = f.at(side * row);
          if (!groundIs(at, {Road::kParking})) continue;
          double half = 0.0;
          placeStatic(thing(kCar, false, half), at, f.heading + kPi / 2 + (rng_.bernoulli(0.5) ? kPi : 0.0));
        }
      }
      return;
    }
    const double s_mid = 0.5 * (s_a + s_b);
    if (rng_.bernoulli(o_.objects.building_probability)) {
      const double length = (s_b - s_a) * rng_.uniform(0.5, 0.95);
      const double depth = rng_.uniform(8.0, 20.0), setback = rng_.uniform(1.0, 6.0);
      const double height = rng_.uniform(4.0, 18.0);
      const RoadFrame f = road_->frameAt(s_mid + rng_.uniform(-0.2, 0.2) * (s_b - s_a - length));
      const Eigen::Vector2d c = f.at(side * (outer + setback + depth / 2));
      const Footprint fp{c, f.heading, length / 2, depth / 2};
      // Every footprint sample must stand on terrain (not on a side street or the road).
      bool ok = true;
      for (double u = -1; u <= 1 && ok; u += 0.25)
        for (double v = -1; v <= 1 && ok; v += 0.25) {
          const Eigen::Vector2d p = c + u * fp.hx * f.tangent + v * fp.hy * f.normal;
          ok = groundIs(p, {Road::kTerrain});
        }
      if (ok) {
        buildings_.push_back(fp);
        stuff(Shape::kBox, c, height / 2, f.heading, fp.hx, fp.hy, height / 2, kBuilding, remission(kBuilding));
        return;
      }
    }
    if (rng_.bernoulli(o_.objects.fence_probability)) {
      const double height = rng_.uniform(0.8, 2.0);
      const float rem = remission(kFence);
      for (double s = s_a; s + 0.5 < s_b; s += 4.0) {
        const RoadFrame f = road_->frameAt(s + 2.0);
        const Eigen::Vector2d c = f.at(side * (outer + 0.4));
        if (!freeTerrain(c, 0.3)) continue;
        stuff(Shape::kBox, c, height / 2, f.heading, std::min(2.0, 0.5 * (s_b - s)), 0.03, height / 2, kFence, rem);
      }
    }
  }

  void parkedVehicle(const Eigen::Vector2d& at, double yaw, double /*s*/) {
    const double u = rng_.uniform();
    const auto& b = o_.objects;
    const std::uint32_t raw = u < b.parked_truck_share                              ? kTruck
                              : u < b.parked_truck_share + b.parked_other_vehicle_share ? kOtherVehicle
                                                                                        : kCar;
    double half = 0.0;
    placeStatic(thing(raw, false, half), at, yaw);
  }

  template <typename F>
  void scatter(double mean, F&& place) {
    const int n = rng_.poisson(mean);
    for (int i = 0; i < n; ++i) {
      const double s = rng_.uniform(road_->beginS(), road_->endS());
      place(s, rng_.bernoulli(0.5) ? 1 : -1);
    }
  }

  void tree(double s, int side) {
    const RoadFrame f = road_->frameAt(s);
    const Eigen::Vector2d at = f.at(side * (sidewalkOuter() + rng_.uniform(1.0, 12.0)));
    const double canopy = rng_.uniform(1.5, 3.5);
    if (!freeTerrain(at, canopy * 0.5)) return;
    const double trunk_h = rng_.uniform(1.8, 3.5), r = rng_.uniform(0.12, 0.3);
    stuff(Shape::kCylinder, at, trunk_h / 2, 0, r, r, trunk_h / 2 + 0.3, kTrunk, remission(kTrunk));
    const double cz = rng_.uniform(1.5, 3.0);
    stuff(Shape::kEllipsoid, at, trunk_h + 0.7 * cz, rng_.uniform(0, kPi), canopy, canopy * rng_.uniform(0.8, 1.2), cz,
          kVegetation, remission(kVegetation));
  }

  void bush(double s, int side) {
    const RoadFrame f = road_->frameAt(s);
    const Eigen::Vector2d at = f.at(side * (sidewalkOuter() + rng_.uniform(0.8, 8.0)));
    const double a = rng_.uniform(0.5, 1.6), c = rng_.uniform(0.4, 1.1);
    if (!freeTerrain(at, 0.2)) return;
    stuff(Shape::kEllipsoid, at, 0.6 * c, rng_.uniform(0, kPi), a, a * rng_.uniform(0.6, 1.0), c, kVegetation,
          remission(kVegetation));
  }

  void pole(double s, int side, bool sign) {
    const RoadFrame f = road_->frameAt(s);
    const Eigen::Vector2d at = f.at(side * (road_->kerbOffset() + 0.3));
    if (!groundIs(at, {Road::kSidewalk})) return;
    const double h = sign ? rng_.uniform(2.2, 3.2) : rng_.uniform(4.5, 9.0);
    const double r = sign ? 0.04 : rng_.uniform(0.08, 0.15);
    stuff(Shape::kCylinder, at, h / 2, 0, r, r, h / 2, kPole, remission(kPole));
    if (sign) {  // a square or round plate facing the traffic
      const double w = rng_.uniform(0.3, 0.45);
      stuff(rng_.bernoulli(0.5) ? Shape::kBox : Shape::kEllipsoid, at, h + w, f.heading, 0.02, w, w, kSign,
            remission(kSign));
    }
  }

  void onSidewalk(double s, int side, std::uint32_t raw) {  // near the sidewalk's outer edge
    const RoadFrame f = road_->frameAt(s);
    const Eigen::Vector2d at = f.at(side * (sidewalkOuter() - 0.45));
    if (!groundIs(at, {Road::kSidewalk})) return;
    double half = 0.0;
    // Parked two-wheelers stand along the kerb line so that they keep the walking lines free.
    placeStatic(thing(raw, false, half), at, f.heading + (raw == kPerson ? rng_.uniform(0, 2 * kPi) : 0.0));
  }

  // ---- movers -------------------------------------------------------------------------------
  bool laneFree(const LaneUser& u) const {
    for (const auto& o : lanes_) {
      if (o.lane != u.lane) continue;
      const double g0 = u.s0 - o.s0, g1 = g0 + (u.velocity - o.velocity) * duration_;
      const double need = u.half_length + o.half_length + 3.0;
      if ((g0 > 0) != (g1 > 0) || std::abs(g0) < need || std::abs(g1) < need) return false;
    }
    return true;
  }

  void movers(double mean, std::uint32_t raw, double v_lo, double v_hi) {
    const int n = rng_.poisson(mean);
    const double lw = o_.road.lane_width;
    for (int i = 0; i < n; ++i) {
      for (int attempt = 0; attempt < 10; ++attempt) {
        const int direction = rng_.bernoulli(0.5) ? 1 : -1;
        const double speed = rng_.uniform(v_lo, v_hi);
        const double s0 = rng_.uniform(road_->beginS(), road_->endS());
        double lateral;
        int lane;
        if (raw == kPerson) {  // sidewalks: one walking line per side and direction
          const int side = rng_.bernoulli(0.5) ? 1 : -1;
          const double inner = direction > 0 ? 0.35 : 0.6;
          lateral = side * (road_->kerbOffset() + inner * o_.road.sidewalk_width + rng_.uniform(-0.1, 0.1));
          lane = 2 + (side > 0 ? 0 : 2) + (direction > 0 ? 0 : 1);
        } else {
          const bool two_wheels = raw == kBicyclist || raw == kMotorcyclist;
          const double off = two_wheels && raw == kBicyclist ? lw - 0.7 : lw / 2 + rng_.uniform(-0.2, 0.2);
          lateral = direction > 0 ? -off : off;  // right-hand traffic
          lane = direction > 0 ? 0 : 1;
        }
        double half = 0.0;
        // Reserve the lane before making the object so that a rejected try uses no instance id.
        const double half_guess = raw == kTruck ? 5.0 : raw == kOtherVehicle ? 6.0 : raw == kCar ? 2.5 : 1.1;
        const LaneUser user{lane, s0, direction * speed, half_guess};
        if (!laneFree(user)) continue;
        lanes_.push_back(user);
        Mover m;
        m.parts = thing(raw, true, half);
        m.s0 = s0;
        m.speed = speed;
        m.lateral = lateral;
        m.direction = direction;
        scene_->movers.push_back(std::move(m));
        break;
      }
    }
  }

  const SynthOptions& o_;
  double duration_;
  Rng& rng_;
  Road* road_ = nullptr;
  Scene* scene_ = nullptr;
  std::vector<Footprint> buildings_;
  std::vector<LaneUser> lanes_;
};

}  // namespace

int Rng::poisson(double mean) {
  if (mean <= 0) return 0;
  if (mean > 50) return std::max(0, static_cast<int>(std::lround(normal(mean, std::sqrt(mean)))));
  const double limit = std::exp(-mean);
  int k = 0;
  for (double p = uniform(); p > limit; p *= uniform()) ++k;
  return k;
}

std::size_t Scene::numPrimitives() const {
  std::size_t n = statics.size();
  for (const auto& m : movers) n += m.parts.size();
  return n;
}

void Scene::primitivesAt(double t, std::vector<Primitive>& out) const {
  out.assign(statics.begin(), statics.end());
  for (const auto& m : movers) {
    const double s = m.s0 + m.direction * m.speed * t;
    const RoadFrame f = road->frameAt(s);
    const Eigen::Vector2d at = f.at(m.lateral);
    const double yaw = f.heading + (m.direction < 0 ? kPi : 0.0);
    const double c = std::cos(yaw), sn = std::sin(yaw);
    for (Primitive p : m.parts) {
      const Eigen::Vector3f local = p.center;
      p.center = Eigen::Vector3f(static_cast<float>(at.x() + c * local.x() - sn * local.y()),
                                 static_cast<float>(at.y() + sn * local.x() + c * local.y()), local.z());
      p.yaw += static_cast<float>(yaw);
      out.push_back(p);
    }
  }
}

Pose Scene::sensorPose(double t) const {
  const RoadFrame f = road->frameAt(ego_speed * t);
  const Eigen::Vector2d at = f.at(ego_lateral);
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(f.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(at.x(), at.y(), sensor_height);
  return pose;
}

Scene buildScene(const SynthOptions& options, double duration, Rng& rng) {
  return Builder(options, duration, rng).build();
}

}  // namespace pls4d::synth
