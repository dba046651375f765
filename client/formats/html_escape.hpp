// Escaping text for HTML and inline SVG (HTML 5 spec, "Escaping a string"): every piece of
// text a report puts into markup goes through this, mission names are user input.
#pragma once

#include <string>
#include <string_view>

namespace geotraj::client {

// & < > " ' replaced by character references, so the result is safe as element content and
// inside a double- or single-quoted attribute value. Invalid UTF-8 is passed through; the
// HTML parser shows it as U+FFFD.
std::string html_escape(std::string_view text);

} // namespace geotraj::client
