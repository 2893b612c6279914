// Dialects as data: the shipped files data/dialects/{checked,usb-iss,usb-i2c}.toml
// reproduce the built-in codecs byte for byte (requests, replies of every status, the
// device side's parse, the probe, the line settings, the open-time handshake), a
// described dialect runs a scan through the simulated bench, and a bad file is refused
// naming file:line.
#include "dofbox/bus/dialect_description.hpp"

#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/install_paths.hpp"
#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/devantech_adapter.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/bus/translator_client.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim/translator_device.hpp"
#include "dofbox/sim/simulated_bench.hpp"

using namespace dofbox;
using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

namespace {

std::filesystem::path shipped(const std::string& name) { return data_directory() / "dialects" / (name + ".toml"); }

class Recording final : public Transport {
 public:
  explicit Recording(Transport& inner) : inner_(inner) {}
  void write(std::span<const std::uint8_t> bytes) override {
    sent.push_back(Bytes(bytes.begin(), bytes.end()));
    inner_.write(bytes);
  }
  std::size_t read_some(std::span<std::uint8_t> buffer, double timeout_ms) override {
    return inner_.read_some(buffer, timeout_ms);
  }
  void discard_input() override { inner_.discard_input(); }
  const std::string& name() const override { return inner_.name(); }
  std::vector<Bytes> sent;

 private:
  Transport& inner_;
};

I2cRequest random_request(std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255), address(0, 0x7f), length(1, static_cast<int>(kMaxTransactionBytes));
  const auto a = static_cast<std::uint8_t>(address(rng));
  const auto r = static_cast<std::uint8_t>(byte(rng));
  const auto n = static_cast<std::size_t>(length(rng));
  if (byte(rng) % 2 == 0) return I2cRequest::read(a, r, n);
  Bytes data(n);
  for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
  return I2cRequest::write(a, r, data);
}

class ShippedDialect : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ShippedDialect, ReproducesTheBuiltInCodecByteForByte) {
  const auto built_in = make_codec(GetParam());
  const DescribedCodec file(load_dialect_description(shipped(GetParam())));
  EXPECT_EQ(file.name(), built_in->name());
  EXPECT_EQ(file.serial_format(), built_in->serial_format());
  EXPECT_EQ(file.detects_corruption(), built_in->detects_corruption());
  EXPECT_EQ(file.has_probe(), built_in->has_probe());
  if (built_in->has_probe()) {
    for (const std::uint8_t a : {std::uint8_t{0x00}, std::uint8_t{0x10}, std::uint8_t{0x7f}}) {
      EXPECT_EQ(file.encode_probe(a), built_in->encode_probe(a));
      EXPECT_EQ(file.decode_probe(a, Bytes{0x00}), built_in->decode_probe(a, Bytes{0x00}));
      EXPECT_EQ(file.decode_probe(a, Bytes{0x01}), built_in->decode_probe(a, Bytes{0x01}));
    }
  }
  std::mt19937 rng{42};
  std::uniform_int_distribution<int> byte(0, 255), status(0, 2);
  for (int i = 0; i < 2000; ++i) {
    const I2cRequest request = random_request(rng);
    const Bytes frame = built_in->encode_request(request);
    ASSERT_EQ(file.encode_request(request), frame) << "request " << i;
    ASSERT_EQ(file.request_size(request), built_in->request_size(request));
    ASSERT_EQ(file.reply_size(request), built_in->reply_size(request));
    // Device side: the same frame parsed to the same request.
    const RequestParse a = built_in->parse_request(frame), b = file.parse_request(frame);
    ASSERT_EQ(b.kind, a.kind) << "request " << i;
    ASSERT_EQ(b.consumed, a.consumed);
    ASSERT_EQ(b.request, a.request);
    // Every proper prefix of the frame waits for more.
    for (std::size_t cut = 1; cut < frame.size(); cut += 7) {
      ASSERT_EQ(file.parse_request(std::span(frame).first(cut)).kind, RequestParse::Kind::incomplete);
    }
    I2cReply reply;
    reply.status = static_cast<I2cStatus>(status(rng));
    if (request.direction == I2cDirection::read && reply.status == I2cStatus::ack) {
      reply.data.resize(request.length);
      for (auto& d : reply.data) d = static_cast<std::uint8_t>(byte(rng));
    }
    const Bytes answer = built_in->encode_reply(request, reply);
    ASSERT_EQ(file.encode_reply(request, reply), answer) << "reply " << i;
    ASSERT_EQ(file.decode_reply(request, answer), built_in->decode_reply(request, answer)) << "reply " << i;
  }
}

TEST_P(ShippedDialect, OpensTheEmulatedAdapterWithTheBuiltInHandshake) {
  const auto built_in = make_codec(GetParam());
  const DescribedCodec file(load_dialect_description(shipped(GetParam())));
  AdapterOpenOptions quick;
  quick.timeout_ms = 100.0;
  std::vector<std::vector<Bytes>> sent;
  const std::vector<const TranslatorCodec*> codecs{built_in.get(), &file};
  for (const TranslatorCodec* codec : codecs) {
    SimulatedClock clock;
    SimulatedBench bench(nominal_module_parameters(), clock);
    InProcessTranslator translator("inproc:" + GetParam(), *codec, bench, FaultPlan{}, TranslatorDeviceOptions{});
    Recording line(translator.transport());
    const AdapterInfo info = open_adapter(line, *codec, quick);
    EXPECT_EQ(info.i2c_test, codec->has_probe());
    TranslatorClient client(line, *codec);
    client.set_adapter(info);
    ModuleBus bus(client);
    EXPECT_EQ(bus.scan().size(), 6u) << codec->name() << (codec == &file ? " (file)" : " (built in)");
    sent.push_back(line.sent);
  }
  // The handshake's bytes are the built-in's (the scans after it too).
  EXPECT_EQ(sent[1], sent[0]);
}

INSTANTIATE_TEST_SUITE_P(Files, ShippedDialect, ::testing::Values("checked", "usb-iss", "usb-i2c"));

TEST(DialectDescription, TheCheckedFileDetectsEveryFlippedReplyBit) {
  const DescribedCodec file(load_dialect_description(shipped("checked")));
  const I2cRequest request = I2cRequest::read(0x10, 0x04, 2);
  const Bytes reply = file.encode_reply(request, I2cReply{I2cStatus::ack, {0x12, 0x34}});
  for (std::size_t i = 0; i < reply.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = reply;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ (1u << bit));
      EXPECT_THROW(file.decode_reply(request, bad), ProtocolError) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(DialectDescription, MakeCodecReadsAFileByPathOrByShippedName) {
  const auto by_path = make_codec(shipped("usb-i2c").string());
  ASSERT_NE(by_path->description(), nullptr);
  EXPECT_EQ(by_path->name(), "usb-i2c");
  EXPECT_EQ(make_codec("checked")->description(), nullptr);  // the built-in stays built in
  try {
    make_codec("no-such-box");
    FAIL() << "an unknown dialect was accepted";
  } catch (const RangeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown translator dialect 'no-such-box'"));
    EXPECT_THAT(e.what(), HasSubstr("checked, usb-i2c, usb-iss"));  // the shipped files listed
  }
}

TEST(DialectDescription, TheDocsWorkedExampleLoadsAndRoundTrips) {
  const DescribedCodec example(load_dialect_description(std::filesystem::path(DOFBOX_SOURCE_DIR) / "docs" /
                                                        "example-dialect.toml"));
  const I2cRequest write = I2cRequest::write(0x12, 0x06, Bytes{0x01, 0x00});
  // docs/protocol.md, "Describing a translator in a file": the worked example's frame.
  EXPECT_EQ(example.encode_request(write), (Bytes{0x02, 0x57, 0x12, 0x06, 0x02, 0x01, 0x00, 0x74, 0x03}));
  const RequestParse parsed = example.parse_request(example.encode_request(write));
  ASSERT_EQ(parsed.kind, RequestParse::Kind::frame);
  EXPECT_EQ(parsed.request, write);
  const I2cRequest read = I2cRequest::read(0x12, 0x00, 1);
  EXPECT_EQ(example.encode_request(read), (Bytes{0x02, 0x52, 0x12, 0x00, 0x01, 0x67, 0x03}));
  const Bytes answer = example.encode_reply(read, I2cReply{I2cStatus::ack, {0xDB}});
  EXPECT_EQ(answer, (Bytes{0x06, 0xDB, 0xE1}));
  EXPECT_EQ(example.decode_reply(read, answer), (I2cReply{I2cStatus::ack, {0xDB}}));
  EXPECT_EQ(example.decode_reply(read, Bytes{0x15, 0x00, 0x15}).status, I2cStatus::nack);
  EXPECT_THROW(example.decode_reply(read, Bytes{0x06, 0xDB, 0xE2}), ProtocolError);
}

TEST(DialectDescription, ABadFileIsRefusedNamingTheLineAndWhatIsWrong) {
  const std::string good_head = R"(name = "box"
description = "a box"
[line]
baud = 9600
data_bits = 8
parity = "none"
stop_bits = 1
[address]
shift = 1
read_bit = 1
write_bit = 0
)";
  const auto refused = [](const std::string& text, const std::string& wanted) {
    try {
      (void)parse_dialect_description(text, "box.toml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const DataError& e) {
      EXPECT_THAT(e.what(), HasSubstr("box.toml")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(wanted)) << e.what();
    }
  };
  const std::string tail = R"(
[reply]
write = "status"
read = "data"
[status]
ack = 1
nack = 0
)";
  refused(good_head + "[checksum]\nkind = \"none\"\n[request]\nwrite = \"55 address register length data\"\n"
                      "read = \"55 address register lenght\"\n" + tail,
          "'lenght' is neither a hex byte");
  refused(good_head + "[checksum]\nkind = \"none\"\n[request]\nwrite = \"55 address register length data checksum\"\n"
                      "read = \"55 address register length\"\n" + tail,
          "the checksum kind is none");
  refused(good_head + "[checksum]\nkind = \"none\"\n[request]\nwrite = \"55 address register length\"\n"
                      "read = \"55 address register length\"\n" + tail,
          "'data' exactly 1 time");
  refused(good_head + "[checksum]\nkind = \"crc16\"\n", "one of none, crc8, sum8, xor8");
  refused(std::string(good_head).replace(good_head.find("parity = \"none\""), 15, "parity = \"even\""),
          "only \"none\"");
}
