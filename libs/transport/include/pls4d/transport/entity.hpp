#pragma once
#include <cstdint>

namespace pls4d::transport {

// Owns one DDS entity handle (dds_entity_t); deleting it deletes its children too.
class Entity {
 public:
  Entity() = default;
  explicit Entity(std::int32_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  std::int32_t handle() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset();

 private:
  std::int32_t handle_ = 0;
};

}  // namespace pls4d::transport
