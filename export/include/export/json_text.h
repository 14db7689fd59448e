#pragma once
// Writing JSON text (RFC 8259) by hand: strings and numbers.

#include <string>
#include <string_view>

namespace hilrig::exporter {

/// Appends `s` as a JSON string literal: quotes, backslashes and control characters escaped;
/// bytes that are not valid UTF-8 become U+FFFD (JSON text must be UTF-8, LCM strings need not).
void AppendJsonString(std::string& out, std::string_view s);

/// The shortest text that reads back as the same double (std::to_chars); NaN and infinities,
/// which JSON cannot hold, are written as null.
void AppendJsonNumber(std::string& out, double v);
/// Likewise for a float (shortest text for the float's value).
void AppendJsonNumber(std::string& out, float v);

}  // namespace hilrig::exporter
