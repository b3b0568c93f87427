// object_registry.cpp — see object_registry.h.
#include "server/daemon/object_registry.h"

#include "server/daemon/ids.h"
#include "server/daemon/service_error.h"

namespace graspd::server {

ObjectRegistry::ObjectRegistry(Database& database, ObjectBuildContext context,
                               std::size_t max_objects)
    : database_(database), context_(std::move(context)), max_objects_(max_objects) {
  next_sequence_ = database_.max_sequence("objects") + 1;
}

std::vector<std::string> ObjectRegistry::restore() {
  std::vector<std::string> failed;
  for (const StoredObjectRow& row : database_.load_objects()) {
    try {
      auto object = build_object(row.spec, context_);
      object->id = row.id;
      object->created_at = row.created_at;
      std::lock_guard lock(mutex_);
      objects_[id_number(row.id, "obj-")] = std::move(object);
    } catch (const std::exception& e) {
      failed.push_back(row.id + ": " + e.what());
    }
  }
  return failed;
}

std::shared_ptr<const StoredObject> ObjectRegistry::submit(const Builder& build) {
  auto full = [&] {
    return ServiceError(Refusal::limit_exceeded, "the server holds " +
                                                     std::to_string(max_objects_) +
                                                     " objects, its limit: delete some first");
  };
  {
    std::lock_guard lock(mutex_);
    if (objects_.size() >= max_objects_) throw full();
  }
  auto object = build();
  object->created_at = unix_time_s();
  std::lock_guard lock(mutex_);
  if (objects_.size() >= max_objects_) throw full();
  const std::int64_t sequence = next_sequence_++;
  object->id = "obj-" + std::to_string(sequence);
  database_.insert_object({object->id, object->spec, object->created_at});
  objects_[sequence] = object;
  return object;
}

std::shared_ptr<const StoredObject> ObjectRegistry::get(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = objects_.find(id_number(id, "obj-"));
  if (it == objects_.end())
    throw ServiceError(Refusal::not_found, "no object '" + id + "'", {{"object", id}});
  return it->second;
}

std::vector<std::shared_ptr<const StoredObject>> ObjectRegistry::list() const {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<const StoredObject>> out;
  for (const auto& [_, object] : objects_) out.push_back(object);
  return out;
}

std::size_t ObjectRegistry::size() const {
  std::lock_guard lock(mutex_);
  return objects_.size();
}

void ObjectRegistry::remove(const std::string& id,
                            const std::function<std::string(const std::string&)>& in_use) {
  std::lock_guard lock(mutex_);
  const auto it = objects_.find(id_number(id, "obj-"));
  if (it == objects_.end())
    throw ServiceError(Refusal::not_found, "no object '" + id + "'", {{"object", id}});
  if (const std::string job = in_use(id); !job.empty())
    throw ServiceError(Refusal::conflict, "object '" + id + "' is used by unfinished job " + job,
                       {{"object", id}, {"job", job}});
  database_.delete_object(id);
  objects_.erase(it);
}

}  // namespace graspd::server
