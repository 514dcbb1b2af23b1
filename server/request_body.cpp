#include "request_body.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace glserve {
namespace {

std::string kib(std::size_t bytes) { return std::to_string(bytes / 1024) + " KiB"; }

}  // namespace

BodyFile::BodyFile(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot create " + path_ + ": " + std::strerror(errno));
}

BodyFile::~BodyFile() { discard(); }

void BodyFile::discard() {
    finish();
    if (!released_) ::unlink(path_.c_str());
    released_ = true;
}

void BodyFile::finish() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

RequestBodyReader::RequestBodyReader(BodyFraming framing, std::size_t maxBody, int sinkFd)
    : framing_(framing),
      maxBody_(maxBody),
      // Generous for any real client (curl's chunks are 64 KiB; a browser's a few KiB), small against the body.
      framingBudget_(16 * 1024 + maxBody / 8),
      step_(framing.kind == BodyFraming::Kind::Chunked ? Step::SizeLine : Step::Data),
      chunkLeft_(framing.kind == BodyFraming::Kind::Length ? framing.length : 0),
      sinkFd_(sinkFd) {
    if (framing.kind == BodyFraming::Kind::None || (framing.kind == BodyFraming::Kind::Length && framing.length == 0))
        state_ = State::Complete;
    else if (framing.kind == BodyFraming::Kind::Length && sinkFd_ < 0)
        body_.reserve(static_cast<std::size_t>(framing.length));
}

RequestBodyReader::State RequestBodyReader::refuse(int status, std::string error) {
    refusal_ = WireRefusal{status, std::move(error)};
    return state_ = State::Refused;
}

RequestBodyReader::State RequestBodyReader::feed(std::string_view& input) {
    if (state_ != State::NeedMore) return state_;
    return framing_.kind == BodyFraming::Kind::Length ? feedLength(input) : feedChunked(input);
}

bool RequestBodyReader::keep(std::string_view data) {
    received_ += data.size();
    if (sinkFd_ < 0) {
        body_.append(data);
        return true;
    }
    while (!data.empty()) {
        const ssize_t n = ::write(sinkFd_, data.data(), data.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : EIO;
            refuse(error == ENOSPC || error == EDQUOT ? 507 : 500,
                   std::string("the server cannot store the body: ") + std::strerror(error));
            return false;
        }
        data.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

RequestBodyReader::State RequestBodyReader::feedLength(std::string_view& input) {
    const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(chunkLeft_, input.size()));
    if (!keep(input.substr(0, take))) return state_;
    input.remove_prefix(take);
    chunkLeft_ -= take;
    return chunkLeft_ == 0 ? state_ = State::Complete : state_;
}

bool RequestBodyReader::readLine(std::string_view& input, std::size_t limit, const char* what) {
    while (!input.empty()) {
        const char c = input.front();
        input.remove_prefix(1);
        if (++framingUsed_ > framingBudget_) {
            refuse(413, "chunked framing over " + kib(framingBudget_) + " (chunks too small, or long extensions); send larger chunks");
            return false;
        }
        if (sawCR_) {
            sawCR_ = false;
            if (c != '\n') {
                refuse(400, std::string("a bare CR in a ") + what + "; lines end in CRLF");
                return false;
            }
            return true;
        }
        if (c == '\r') {
            sawCR_ = true;
        } else if (c == '\n') {
            refuse(400, std::string("a bare LF in a ") + what + "; lines end in CRLF");
            return false;
        } else if (line_.size() >= limit) {
            refuse(400, limit == 0 ? std::string("chunk data longer than its declared size")
                                   : std::string("a ") + what + " over " + std::to_string(limit) + " bytes");
            return false;
        } else {
            line_ += c;
        }
    }
    return false;
}

RequestBodyReader::State RequestBodyReader::acceptSizeLine() {
    const std::size_t digits = static_cast<std::size_t>(
        std::find_if(line_.begin(), line_.end(), [](char c) { return !std::isxdigit(static_cast<unsigned char>(c)); }) - line_.begin());
    if (digits == 0) return refuse(400, "a chunk must start with its size in hexadecimal");
    const std::string_view rest = std::string_view(line_).substr(digits);
    // chunk-ext: optional whitespace, then ";" and the extension (ignored, but bounded by the line's limit).
    const std::size_t ext = rest.find_first_not_of(" \t");
    if (ext != std::string_view::npos && rest[ext] != ';') return refuse(400, "a chunk size followed by something other than ;extension");
    const std::string_view size = std::string_view(line_).substr(0, digits);
    const std::size_t significant = size.size() - std::min(size.find_first_not_of('0'), size.size());
    const std::uint64_t length = significant > 15 ? UINT64_MAX : std::stoull(std::string(size), nullptr, 16);
    line_.clear();
    if (length > maxBody_ - received_) return refuse(413, "request body over the " + kib(maxBody_) + " limit");
    if (length == 0) {
        step_ = Step::Trailers;
        return state_;
    }
    chunkLeft_ = length;
    if (sinkFd_ < 0) body_.reserve(body_.size() + static_cast<std::size_t>(length));
    step_ = Step::Data;
    return state_;
}

RequestBodyReader::State RequestBodyReader::acceptTrailerLine() {
    if (line_.empty()) return state_ = State::Complete;
    if (line_.front() == ' ' || line_.front() == '\t') return refuse(400, "a trailer line starting with whitespace (obs-fold)");
    const std::size_t colon = line_.find(':');
    if (colon == 0 || colon == std::string::npos || line_[colon - 1] == ' ' || line_[colon - 1] == '\t')
        return refuse(400, "a trailer line that is not NAME: value");
    trailerBytes_ += line_.size() + 2;  // trailers are read and dropped: nothing here uses one
    line_.clear();
    if (trailerBytes_ > kMaxTrailerBytes) return refuse(431, "trailers over " + kib(kMaxTrailerBytes));
    return state_;
}

RequestBodyReader::State RequestBodyReader::feedChunked(std::string_view& input) {
    while (state_ == State::NeedMore && !input.empty()) {
        switch (step_) {
            case Step::SizeLine:
                if (readLine(input, kMaxChunkLineBytes, "chunk-size line")) acceptSizeLine();
                break;
            case Step::Data: {
                const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(chunkLeft_, input.size()));
                if (!keep(input.substr(0, take))) break;
                input.remove_prefix(take);
                chunkLeft_ -= take;
                if (chunkLeft_ == 0) step_ = Step::DataEnd;
                break;
            }
            case Step::DataEnd:
                if (readLine(input, 0, "chunk's end")) step_ = Step::SizeLine;
                break;
            case Step::Trailers:
                if (readLine(input, kMaxTrailerBytes, "trailer line")) acceptTrailerLine();
                break;
        }
    }
    return state_;
}

}  // namespace glserve
