// object_registry.h — the objects the server holds, by id ("obj-N"), persisted in the database
// so that a restarted server has the same objects under the same ids.
//
// Thread safety: all methods may be called from any thread. submit() and restore() build
// objects (expensive) outside the registry's lock.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/daemon/database.h"
#include "server/daemon/stored_object.h"

namespace graspd::server {

class ObjectRegistry {
 public:
  ObjectRegistry(Database& database, ObjectBuildContext context, std::size_t max_objects);

  // Rebuilds every stored object (build_object on its stored spec); returns the ids that could not
  // be rebuilt (with reasons), which are kept in the database but not served.
  std::vector<std::string> restore();

  // Adds the object that `build` makes (its spec is what the database keeps): assigns the next
  // id, persists. Throws ServiceError(limit_exceeded) when max_objects are held, checked before
  // `build` runs (building is expensive) and again after; what `build` throws passes through
  // (the handler parses the wire and builds: build_object in stored_object.h).
  using Builder = std::function<std::shared_ptr<StoredObject>()>;
  std::shared_ptr<const StoredObject> submit(const Builder& build);

  // Throws ServiceError(not_found).
  std::shared_ptr<const StoredObject> get(const std::string& id) const;
  std::vector<std::shared_ptr<const StoredObject>> list() const;
  std::size_t size() const;

  // `in_use` returns the id of an unfinished job that uses the object, or "".
  // Throws ServiceError(not_found or conflict).
  void remove(const std::string& id, const std::function<std::string(const std::string&)>& in_use);

  const ObjectBuildContext& context() const { return context_; }

 private:
  Database& database_;
  ObjectBuildContext context_;
  std::size_t max_objects_;
  mutable std::mutex mutex_;
  std::map<std::int64_t, std::shared_ptr<const StoredObject>> objects_;  // by id number
  std::int64_t next_sequence_ = 1;
};

}  // namespace graspd::server
