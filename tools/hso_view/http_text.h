// The text of HTTP requests that the server reads itself: query strings and Host headers.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace hso_view {

// %XX decoded (a malformed escape stays as it is); '+' becomes a space when plus_is_space (in
// query strings, as HTML forms encode them).
std::string percent_decode(std::string_view text, bool plus_is_space);

// "a=1&b=x%20y&c" -> {a: 1, b: x y, c: ""}; empty pieces are skipped, repeats kept.
std::multimap<std::string, std::string> parse_query(std::string_view query);

// The host of a Host header value, lower case, without its port: "[::1]:8080" -> "::1",
// "Example.org:80" -> "example.org", "127.0.0.1" -> "127.0.0.1". "" for a malformed value.
std::string host_of(std::string_view host_header);

}  // namespace hso_view
