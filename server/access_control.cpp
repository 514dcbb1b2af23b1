#include "access_control.h"

namespace glserve {

bool constantTimeEquals(std::string_view a, std::string_view b) {
    const std::size_t n = a.size() > b.size() ? a.size() : b.size();
    unsigned char difference = a.size() == b.size() ? 0 : 1;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
        const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
        difference |= static_cast<unsigned char>(x ^ y);
    }
    return difference == 0;
}

bool bearerAuthorized(std::string_view header, std::string_view token) {
    if (token.empty()) return true;
    constexpr std::string_view scheme = "Bearer ";
    if (header.size() < scheme.size() || header.substr(0, scheme.size()) != scheme) return false;
    return constantTimeEquals(header.substr(scheme.size()), token);
}

}  // namespace glserve
