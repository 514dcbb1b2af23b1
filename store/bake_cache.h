// Models from --models files baked once into the store's cache, keyed by their content: a second start reads them instead of building them again.
#pragma once

#include <cstdint>
#include <string>

#include "model/model.h"

namespace glserve {

class BakeCache {
public:
    // `folder`: where the baked files live (created if missing); `identity`:
    // the build's (kRenderVersion), a baked file of another build is re-baked.
    BakeCache(std::string folder, std::string identity);

    struct Loaded {
        Model model;
        bool fromCache = false;  // read from its baked file; else loaded and baked now
        std::string why;         // when not from the cache: why not ("no baked file", "stale: ...", "damaged: ...")
        double milliseconds = 0.0;
    };

    // The model at `path`: from the baked file keyed by the SHA-256 of its
    // bytes, its real path and the options' limits, when that file is whole,
    // of this build and every file the model
    // named (its buffers, images, material files) still has the bytes it had,
    // or is still absent; otherwise loadModel(path, options), and the result
    // written as that baked file (durably) for next time. Throws ModelError as
    // loadModel does; a cache that cannot be written costs a warning in `why`, not the model.
    Loaded load(const std::string& path, const ModelLoadOptions& options) const;

    const std::string& folder() const { return folder_; }

private:
    std::string folder_, identity_;
};

}  // namespace glserve
