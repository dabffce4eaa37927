#include "http_text.h"

#include <cctype>

namespace hso_view {

namespace {

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

std::string percent_decode(std::string_view text, bool plus_is_space) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '%' && i + 2 < text.size() && hex_value(text[i + 1]) >= 0 && hex_value(text[i + 2]) >= 0) {
            out += char(hex_value(text[i + 1]) * 16 + hex_value(text[i + 2]));
            i += 2;
        } else {
            out += plus_is_space && c == '+' ? ' ' : c;
        }
    }
    return out;
}

std::multimap<std::string, std::string> parse_query(std::string_view query) {
    std::multimap<std::string, std::string> params;
    while (!query.empty()) {
        const size_t amp = query.find('&');
        const std::string_view piece = query.substr(0, amp);
        query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
        if (piece.empty()) continue;
        const size_t eq = piece.find('=');
        params.emplace(percent_decode(piece.substr(0, eq), true),
                       eq == std::string_view::npos ? std::string() : percent_decode(piece.substr(eq + 1), true));
    }
    return params;
}

std::string host_of(std::string_view h) {
    std::string_view host = h;
    if (!h.empty() && h[0] == '[') {  // an IPv6 literal
        const size_t close = h.find(']');
        if (close == std::string_view::npos) return "";
        host = h.substr(1, close - 1);
        const std::string_view rest = h.substr(close + 1);
        if (!rest.empty() && rest[0] != ':') return "";
    } else {
        const size_t colon = h.find(':');
        if (colon != std::string_view::npos) host = h.substr(0, colon);
    }
    std::string out;
    for (char c : host) out += char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

}  // namespace hso_view
