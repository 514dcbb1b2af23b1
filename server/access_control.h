// Who may call what: the bearer token of the render routes, and the one origin CORS admits.
#pragma once

#include <string>
#include <string_view>

namespace glserve {

// Compares in time that depends on the lengths only, never on where the
// strings first differ, so that timing does not reveal the token.
bool constantTimeEquals(std::string_view a, std::string_view b);

// "Bearer <token>" holds `token` (an empty token admits everyone).
bool bearerAuthorized(std::string_view authorizationHeader, std::string_view token);

}  // namespace glserve
