#include "encode_gate.h"

#include <stdexcept>
#include <utility>

namespace glserve {
namespace {

// ms per megapixel, measured at 512x512 on the house (2 cores, llvmpipe's
// machine): fast engine 0.5 ms, libdeflate 1 unfiltered 2.0 ms, libpng's
// defaults 19.6 ms; level 9 with every filter 2.25 s at 2048x2048.
double pngMsPerMegapixel(const PngOptions& png) {
    if (png.engine == PngEngine::Fast && png.level == 1 && png.filter == PngFilter::None) return 2.5;
    const double filterFactor = png.filter == PngFilter::All ? 2.0 : 1.0;
    if (png.level <= 1) return 10.0 * filterFactor;
    if (png.level <= 3) return 20.0 * filterFactor;
    if (png.level <= 6) return 60.0 * filterFactor;
    return 300.0 * filterFactor;
}

}  // namespace

double estimatedEncodeMs(const RenderRequest& request) {
    const double megapixels = double(request.width) * double(request.height) / 1e6;
    if (request.format == FrameFormat::Jpeg) return 3.0 * megapixels;  // q85 4:2:0 ~0.7 ms at 512x512
    return pngMsPerMegapixel(request.png) * megapixels;
}

EncodeGate::EncodeGate(int heavySlots, double heavyMs) : heavySlots_(heavySlots), heavyMs_(heavyMs) {
    if (heavySlots < 1) throw std::invalid_argument("EncodeGate needs at least one heavy slot");
}

std::optional<EncodeGate::Ticket> EncodeGate::admit(const RenderRequest& request) {
    if (!isHeavy(request)) return Ticket{};
    int used = inUse_.load();
    do {
        if (used >= heavySlots_) return std::nullopt;
    } while (!inUse_.compare_exchange_weak(used, used + 1));
    return Ticket(&inUse_);
}

EncodeGate::Ticket::Ticket(Ticket&& other) noexcept : inUse_(std::exchange(other.inUse_, nullptr)) {}

EncodeGate::Ticket& EncodeGate::Ticket::operator=(Ticket&& other) noexcept {
    if (this != &other) {
        if (inUse_) inUse_->fetch_sub(1);
        inUse_ = std::exchange(other.inUse_, nullptr);
    }
    return *this;
}

EncodeGate::Ticket::~Ticket() {
    if (inUse_) inUse_->fetch_sub(1);
}

}  // namespace glserve
