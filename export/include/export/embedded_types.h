#pragma once
// The .lcm sources of this build (lcmtypes/*.lcm), compiled in when CMake configures the build,
// for logs that do not carry their own types (HILRIG_LOG_META).

#include <vector>

#include "export/type_set.h"

namespace hilrig::exporter {

/// One per file, sorted by file name; origin "lcmtypes/<file>.lcm (built in)".
const std::vector<TypeSource>& EmbeddedTypeSources();

/// A TypeSet of EmbeddedTypeSources(). @throws LcmParseError when one does not parse (a test
/// checks that they all do).
TypeSet BuiltInTypes();

}  // namespace hilrig::exporter
