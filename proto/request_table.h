// request_table.h — a request described once, as a table of fields: a job's request struct
// (requests.h) and, for each member, its wire definition (name with its unit, type, range,
// choices, help) and how it is read from and written to JSON.
//
// Everything that names a request's parameters comes from its table: the method table's
// parameters and their documented defaults (so rpc.discover and proto/README.md state them),
// the server's parsing (request_from_json: a member the request leaves out takes the struct's
// own default), the command lines' flags (request_flags.h), and the JSON a client sends
// (request_json). A default is stated once, as the struct member's initialiser; a range once,
// in its ParamSpec.
//
// Tables are constant after their first use; every function here is pure and thread-safe.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "proto/schema.h"

namespace graspd::proto {

// Where a field is a command-line flag too. Some only mean something to the server (a job's
// report folder name, a label); the in-process commands leave those out.
enum class FieldUse { everywhere, server_only };

template <class Request>
struct RequestField {
  ParamSpec spec;  // its default_value is the struct's own default, written as JSON
  FieldUse use = FieldUse::everywhere;
  std::function<void(Request&, const nlohmann::json&)> read;  // a validated value into the struct
  std::function<nlohmann::json(const Request&)> write;        // the struct's value as JSON
};

template <class Request>
using RequestTable = std::vector<RequestField<Request>>;

namespace request_row {
template <class M>
struct member_of;
template <class C, class T>
struct member_of<T C::*> {
  using owner = C;
  using type = T;
};
}  // namespace request_row

// A row for `Member` (&Request::seed) with nlohmann's conversions of its type; the documented
// default is Request{}'s value unless `spec` states none on purpose (an optional member: null).
template <auto Member>
RequestField<typename request_row::member_of<decltype(Member)>::owner> request_field(
    ParamSpec spec, FieldUse use = FieldUse::everywhere) {
  using R = typename request_row::member_of<decltype(Member)>::owner;
  using T = typename request_row::member_of<decltype(Member)>::type;
  RequestField<R> f;
  f.use = use;
  f.read = [](R& r, const nlohmann::json& value) { r.*Member = value.get<T>(); };
  f.write = [](const R& r) { return nlohmann::json(r.*Member); };
  spec.default_value = f.write(R{});
  // An empty list, object or string means "none given", not a value to document.
  const nlohmann::json& d = spec.default_value;
  if ((d.is_array() || d.is_object()) ? d.empty() : d.is_string() && d.get<std::string>().empty())
    spec.default_value = nullptr;
  f.spec = std::move(spec);
  return f;
}

// A row whose JSON form is not the member's own (an optional object, a list of structs).
template <class Request>
RequestField<Request> request_field(ParamSpec spec,
                                    std::function<void(Request&, const nlohmann::json&)> read,
                                    std::function<nlohmann::json(const Request&)> write,
                                    FieldUse use = FieldUse::everywhere) {
  RequestField<Request> f{std::move(spec), use, std::move(read), std::move(write)};
  f.spec.default_value = f.write(Request{});
  return f;
}

// The parameters of a method that takes this request, in table order.
template <class Request>
std::vector<ParamSpec> request_params(const RequestTable<Request>& table) {
  std::vector<ParamSpec> specs;
  for (const RequestField<Request>& f : table) specs.push_back(f.spec);
  return specs;
}

// The request in `params` (already checked by validate_params against request_params(table);
// members not in the table are ignored): each field it gives, the struct's default for the
// rest. Throws nlohmann::json::exception only for params that skipped the validation.
template <class Request>
Request request_from_json(const RequestTable<Request>& table, const nlohmann::json& params) {
  Request r;
  for (const RequestField<Request>& f : table)
    if (const auto it = params.find(f.spec.name); it != params.end() && !it->is_null())
      f.read(r, *it);
  return r;
}

// The request as params: every field that differs from its default (a server fills in the
// rest), or every field with `all`.
template <class Request>
nlohmann::json request_json(const RequestTable<Request>& table, const Request& r,
                            bool all = false) {
  const Request defaults;
  nlohmann::json out = nlohmann::json::object();
  for (const RequestField<Request>& f : table) {
    nlohmann::json value = f.write(r);
    if (value.is_null()) continue;
    if (all || value != f.write(defaults)) out[f.spec.name] = std::move(value);
  }
  return out;
}

}  // namespace graspd::proto
