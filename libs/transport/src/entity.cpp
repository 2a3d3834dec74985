#include "pls4d/transport/entity.hpp"

#include <dds/dds.h>

namespace pls4d::transport {

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

void Entity::reset() {
  // Deleting can only fail for an already-deleted handle (a parent went first): nothing to do.
  if (handle_ > 0) (void)dds_delete(handle_);
  handle_ = 0;
}

}  // namespace pls4d::transport
