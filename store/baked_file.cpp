#include "baked_file.h"

#include <cstring>

#include "durable_file.h"
#include "model/model_codec.h"
#include "sha256.h"

namespace glserve {
namespace {

constexpr char kMagic[8] = {'G', 'L', 'S', 'B', 'A', 'K', 'E', '\n'};

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void putU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void putText(std::vector<std::uint8_t>& out, std::string_view s) {
    putU32(out, static_cast<std::uint32_t>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
}

// Little-endian reads of a header whose every length is checked against what is left.
class HeaderReader {
public:
    HeaderReader(std::span<const std::uint8_t> bytes, const std::string& name) : bytes_(bytes), name_(name) {}
    [[noreturn]] void damaged(const std::string& what) const {
        throw BakedFileError(name_ + ": baked file is damaged: " + what, false);
    }
    std::uint64_t get(int width, const char* what) {
        if (static_cast<std::size_t>(width) > left()) damaged(std::string("it ends inside ") + what);
        std::uint64_t v = 0;
        for (int i = 0; i < width; ++i) v |= static_cast<std::uint64_t>(bytes_[at_ + i]) << (8 * i);
        at_ += static_cast<std::size_t>(width);
        return v;
    }
    std::string text(const char* what) {
        const auto n = get(4, what);
        if (n > left()) damaged(std::string("it ends inside ") + what);
        std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), static_cast<std::size_t>(n));
        at_ += static_cast<std::size_t>(n);
        return s;
    }
    std::span<const std::uint8_t> take(std::size_t n, const char* what) {
        if (n > left()) damaged(std::string("it ends inside ") + what);
        const auto s = bytes_.subspan(at_, n);
        at_ += n;
        return s;
    }
    std::size_t left() const { return bytes_.size() - at_; }

private:
    std::span<const std::uint8_t> bytes_;
    std::size_t at_ = 0;
    const std::string& name_;
};

}  // namespace

std::vector<std::uint8_t> bakedFileBytes(const Model& model, const std::vector<BakedSource>& sources,
                                         std::string_view buildIdentity) {
    std::vector<std::uint8_t> body;
    putU32(body, static_cast<std::uint32_t>(sources.size()));
    for (const BakedSource& s : sources) {
        putText(body, s.name);
        putText(body, s.sha256);
    }
    const std::vector<std::uint8_t> payload = encodeModel(model);
    putU64(body, payload.size());
    body.insert(body.end(), payload.begin(), payload.end());

    std::vector<std::uint8_t> out(kMagic, kMagic + sizeof kMagic);
    putU32(out, kBakedFormatVersion);
    putText(out, buildIdentity);
    putU64(out, body.size());
    Sha256 sha;
    sha.update(body);
    const auto digest = sha.finish();
    out.insert(out.end(), digest.begin(), digest.end());
    out.insert(out.end(), body.begin(), body.end());
    return out;
}

BakedModel parseBakedFile(std::span<const std::uint8_t> bytes, std::string_view buildIdentity, const std::string& name) {
    HeaderReader r(bytes, name);
    const auto magic = r.take(sizeof kMagic, "its magic");
    if (std::memcmp(magic.data(), kMagic, sizeof kMagic) != 0) r.damaged("it does not start with GLSBAKE");
    const auto version = r.get(4, "its version");
    if (version != kBakedFormatVersion)
        throw BakedFileError(name + ": baked in format " + std::to_string(version) + ", this build reads " +
                                 std::to_string(kBakedFormatVersion),
                             true);
    const std::string identity = r.text("its build identity");
    if (identity != buildIdentity)
        throw BakedFileError(name + ": baked by build " + identity + ", this is " + std::string(buildIdentity), true);
    const auto length = r.get(8, "its length");
    if (length != r.left() - std::min<std::size_t>(r.left(), 32))
        r.damaged("its length says " + std::to_string(length) + " bytes, it holds " + std::to_string(r.left() - std::min<std::size_t>(r.left(), 32)));
    const auto stored = r.take(32, "its checksum");
    const auto body = r.take(static_cast<std::size_t>(length), "its body");
    Sha256 sha;
    sha.update(body);
    const auto digest = sha.finish();
    if (std::memcmp(digest.data(), stored.data(), digest.size()) != 0) r.damaged("its SHA-256 does not match its bytes");

    HeaderReader b(body, name);
    BakedModel baked;
    const auto sources = b.get(4, "its source count");
    if (sources > b.left() / 8) b.damaged("it claims more sources than it holds");
    for (std::uint64_t i = 0; i < sources; ++i) {
        BakedSource s;
        s.name = b.text("a source's name");
        s.sha256 = b.text("a source's digest");
        baked.sources.push_back(std::move(s));
    }
    const auto payloadLength = b.get(8, "the model's length");
    if (payloadLength != b.left()) b.damaged("the model's length does not match what follows");
    try {
        baked.model = decodeModel(b.take(static_cast<std::size_t>(payloadLength), "the model"), name);
    } catch (const ModelError& e) {
        throw BakedFileError(e.what(), false);
    }
    return baked;
}

BakedModel readBakedFile(const std::string& path, std::string_view buildIdentity, std::uint64_t maxBytes) {
    try {
        // Mapped, its pages taken from the page cache in one batch: a copy
        // into fresh memory first would fault each page in on its own.
        const MappedFile mapped(path, maxBytes);
        return parseBakedFile(mapped.bytes(), buildIdentity, path);
    } catch (const StoreError& e) {
        throw BakedFileError(e.what(), false);
    }
}

}  // namespace glserve
