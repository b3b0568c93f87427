// dch_fields.h — the DCH parameters as one table (core/common/param_table.h): name, unit,
// range and meaning of every field of DchParams and its FrameParams.
//
// The table is the single source for everything that names a DCH parameter: `graspd
// describe`'s flags (`--radius-m`, `--band-shape full_line`), the server's descriptor.compute
// parameters and their OpenRPC specs, the parameters written beside descriptor files, and the
// engine cache's key (dch_params_key). Names carry their unit; angles are stated in degrees and
// held in radians. A field of DchParams without a row is invisible to all of them: add the row
// with the field (a size check in dch_fields.cpp fails until then).
#pragma once

#include <vector>

#include "core/common/param_table.h"
#include "core/features/dch.h"

namespace graspd {

using DchField = ParamField<DchParams>;

// In the order a person reads them: support, bands, statistic, frame.
const std::vector<DchField>& dch_fields();

}  // namespace graspd
