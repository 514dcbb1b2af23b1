// Strong ETags for frames: a hash of everything that decides a frame's bytes, known before rendering.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "render_request.h"

namespace glserve {

// `rendererIdentity` (GL_RENDERER and GL_VERSION) joins the key: another
// driver may round differently, so its bytes get another tag; so does the
// model's content hash (Model::contentHash), since servers may load different ones.
std::string frameETag(const RenderRequest& request, const View& view, std::string_view rendererIdentity,
                      std::uint64_t modelHash);

// If-None-Match holds `etag` (a list of tags, or "*").
bool ifNoneMatchHits(std::string_view ifNoneMatch, std::string_view etag);

}  // namespace glserve
