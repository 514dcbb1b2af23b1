// The edge's one reader of a request (server/request_head.h, server/request_body.h), without a socket:
// the same bytes give the same head however they are split, a refusal stops at the byte that breaks
// a rule, and a body is decoded by its framing within its limits.
#include <gtest/gtest.h>

#include <string>

#include "server/request_body.h"
#include "server/request_head.h"

namespace glserve {
namespace {

const std::string kHead = "POST /render?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 2\r\nX-Tab:\tb c \r\n\r\n";

// Feeds `bytes` in pieces of `step`; returns the parser and what it left unread.
RequestHeadParser feedInSteps(const std::string& bytes, std::size_t step, std::string* rest) {
    RequestHeadParser parser;
    std::size_t at = 0;
    while (at < bytes.size() && parser.state() == RequestHeadParser::State::NeedMore) {
        std::string_view piece = std::string_view(bytes).substr(at, step);
        const std::size_t before = piece.size();
        parser.feed(piece);
        at += before - piece.size();
        if (!piece.empty()) break;  // it stopped inside the piece
    }
    *rest = bytes.substr(at);
    return parser;
}

TEST(RequestHead, TheSameHeadHoweverTheBytesAreSplit) {
    for (std::size_t step : {1u, 2u, 7u, 1000u}) {
        std::string rest;
        RequestHeadParser p = feedInSteps(kHead + "{}", step, &rest);
        ASSERT_EQ(p.state(), RequestHeadParser::State::Complete) << step;
        EXPECT_EQ(rest, "{}") << "the body is left for the body reader";
        const RequestHead& h = p.head();
        EXPECT_EQ(h.method, "POST");
        EXPECT_EQ(h.target, "/render?x=1");
        EXPECT_EQ(h.version, "HTTP/1.1");
        ASSERT_EQ(h.fields.size(), 3u);
        EXPECT_EQ(h.fields[2].second, "b c") << "surrounding whitespace trimmed, inner kept";
        EXPECT_EQ(h.bytes, kHead.size());
    }
}

TEST(RequestHead, ARefusalStopsAtTheByteThatBreaksTheRule) {
    std::string rest;
    const RequestHeadParser p = feedInSteps("GET / HTTP/1.1\r\nHost: a\nX: smuggled\r\n\r\n", 1000, &rest);
    ASSERT_EQ(p.state(), RequestHeadParser::State::Refused);
    EXPECT_EQ(p.refusal().status, 400);
    EXPECT_NE(p.refusal().error.find("bare LF"), std::string::npos);
    EXPECT_EQ(rest, "X: smuggled\r\n\r\n") << "nothing past the bare LF is read";
}

TEST(RequestHead, AColonWithoutANameIsRefused) {
    for (const std::string& line : {std::string(":x"), ":" + std::string(600, 'a')}) {
        std::string rest;
        const RequestHeadParser p = feedInSteps("GET / HTTP/1.1\r\nHost: a\r\n" + line + "\r\n\r\n", 3, &rest);
        ASSERT_EQ(p.state(), RequestHeadParser::State::Refused);
        EXPECT_EQ(p.refusal().status, 400);
    }
}

TEST(RequestHead, EmptyLinesBeforeARequestAreNotItsStart) {
    RequestHeadParser p;
    std::string_view crlf = "\r\n";
    p.feed(crlf);
    EXPECT_FALSE(p.started()) << "a CRLF after the last body does not start a head (nor its deadline)";
    std::string_view request = "GET / HTTP/1.1\r\nHost: a\r\n\r\n";
    p.feed(request);
    EXPECT_TRUE(p.started());
    EXPECT_EQ(p.state(), RequestHeadParser::State::Complete);
    RequestHeadParser flood;
    std::string_view many = "\r\n\r\n\r\n\r\n";
    flood.feed(many);
    EXPECT_EQ(flood.state(), RequestHeadParser::State::Refused) << "a few empty lines are forgiven, not a flood";
}

TEST(RequestHead, LimitsAreCountedAsBytesArrive) {
    std::string rest;
    const RequestHeadParser big = feedInSteps("GET / HTTP/1.1\r\nHost: a\r\n" + std::string(40 * 1024, 'X'), 4096, &rest);
    ASSERT_EQ(big.state(), RequestHeadParser::State::Refused);
    EXPECT_EQ(big.refusal().status, 431);
    const RequestHeadParser target = feedInSteps("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n", 100, &rest);
    EXPECT_EQ(target.refusal().status, 414);
    std::string fields = "GET / HTTP/1.1\r\n";
    for (int i = 0; i < 101; ++i) fields += "X" + std::to_string(i) + ": y\r\n";
    EXPECT_EQ(feedInSteps(fields + "\r\n", 1000, &rest).refusal().status, 431);
}

TEST(RequestHead, FramingIsDecidedOnce) {
    auto framing = [](const std::string& fields, const std::string& version = "HTTP/1.1") {
        RequestHeadParser p;
        const std::string bytes = "POST / " + version + "\r\nHost: a\r\n" + fields + "\r\n";
        std::string_view view(bytes);
        p.feed(view);
        return bodyFramingOf(p.head(), 64 * 1024);
    };
    EXPECT_EQ(std::get<BodyFraming>(framing("Content-Length: 0012\r\nContent-Length: 12\r\n")).length, 12u);
    EXPECT_EQ(std::get<BodyFraming>(framing("Transfer-Encoding: CHUNKED\r\n")).kind, BodyFraming::Kind::Chunked);
    EXPECT_EQ(std::get<BodyFraming>(framing("")).kind, BodyFraming::Kind::None);
    EXPECT_EQ(std::get<WireRefusal>(framing("Content-Length: 99999999999999999999\r\n")).status, 413);
    EXPECT_EQ(std::get<WireRefusal>(framing("Content-Length: 1,2\r\n")).status, 400);
    EXPECT_EQ(std::get<WireRefusal>(framing("Transfer-Encoding: gzip, chunked\r\n")).status, 501);
    EXPECT_EQ(std::get<WireRefusal>(framing("Transfer-Encoding: chunked\r\n", "HTTP/1.0")).status, 400);
}

std::string decodeInSteps(const std::string& body, std::size_t step, RequestBodyReader& reader, std::string* rest) {
    std::size_t at = 0;
    while (at < body.size() && reader.state() == RequestBodyReader::State::NeedMore) {
        std::string_view piece = std::string_view(body).substr(at, step);
        const std::size_t before = piece.size();
        reader.feed(piece);
        at += before - piece.size();
    }
    *rest = body.substr(at);
    return reader.state() == RequestBodyReader::State::Complete ? reader.takeBody() : "";
}

TEST(RequestBody, ChunkedDecodesTheSameHoweverSplit) {
    const std::string wire = "4;ext=1\r\nWiki\r\n6\r\npedia \r\nE\r\nin \r\n\r\nchunks.\r\n0\r\nTrailer: x\r\n\r\nNEXT";
    for (std::size_t step : {1u, 3u, 1000u}) {
        RequestBodyReader reader({BodyFraming::Kind::Chunked, 0}, 1024);
        std::string rest;
        EXPECT_EQ(decodeInSteps(wire, step, reader, &rest), "Wikipedia in \r\n\r\nchunks.") << step;
        EXPECT_EQ(rest, "NEXT") << "a pipelined request after the body stays unread";
    }
}

TEST(RequestBody, LimitsHoldWhateverTheFraming) {
    std::string rest;
    RequestBodyReader huge({BodyFraming::Kind::Chunked, 0}, 1024);
    decodeInSteps("ffffffffffffffffffff\r\n", 1000, huge, &rest);
    EXPECT_EQ(huge.refusal().status, 413) << "a chunk size past 64 bits";
    RequestBodyReader over({BodyFraming::Kind::Chunked, 0}, 1024);
    decodeInSteps("400\r\n" + std::string(1024, 'a') + "\r\n1\r\n", 1000, over, &rest);
    EXPECT_EQ(over.refusal().status, 413) << "refused at the size line that would pass the limit";
    RequestBodyReader tiny({BodyFraming::Kind::Chunked, 0}, 1024);
    std::string ones;
    for (int i = 0; i < 5000; ++i) ones += "1\r\na\r\n";
    decodeInSteps(ones, 1000, tiny, &rest);
    EXPECT_EQ(tiny.refusal().status, 413) << "one-byte chunks past the framing budget";
    RequestBodyReader length({BodyFraming::Kind::Length, 5}, 1024);
    EXPECT_EQ(decodeInSteps("helloGET", 2, length, &rest), "hello");
    EXPECT_EQ(rest, "GET");
}

}  // namespace
}  // namespace glserve
