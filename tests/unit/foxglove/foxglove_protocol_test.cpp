#include "foxglove/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace octosim::foxglove {
namespace {

using nlohmann::json;

TEST(FoxgloveProtocol, ChoosesTheFirstOfferedSubprotocolItSpeaks) {
  EXPECT_EQ(choose_subprotocol("foxglove.sdk.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(choose_subprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol("x, foxglove.websocket.v1 ,foxglove.sdk.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol(" foxglove.sdk.v1\t, foxglove.websocket.v1"), "foxglove.sdk.v1");
  EXPECT_FALSE(choose_subprotocol(""));
  EXPECT_FALSE(choose_subprotocol("foxglove.sdk.v2, json"));
  EXPECT_FALSE(choose_subprotocol("foxglove.sdk.v1x"));
  EXPECT_FALSE(choose_subprotocol(","));
}

TEST(FoxgloveProtocol, MessageDataHeaderIsLittleEndian) {
  const auto h = message_data_header(0x01020304u, 0x1122334455667788ull);
  const std::array<std::uint8_t, 13> want{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77,
                                          0x66, 0x55, 0x44, 0x33, 0x22, 0x11};
  EXPECT_EQ(h, want);
  const auto t = time_message(1'700'000'000'123'456'789ull);
  EXPECT_EQ(t[0], 0x02);
  std::uint64_t back = 0;
  for (int i = 0; i < 8; ++i) back |= std::uint64_t{t[1 + i]} << (8 * i);
  EXPECT_EQ(back, 1'700'000'000'123'456'789ull);
}

TEST(FoxgloveProtocol, ServerMessagesHaveTheSpecsFields) {
  const json info = json::parse(server_info("octosim", {"time", "clientPublish"}, "s1", {{"run", "r1"}}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "octosim");
  EXPECT_EQ(info["capabilities"], json({"time", "clientPublish"}));
  EXPECT_EQ(info["supportedEncodings"], json({"json"}));
  EXPECT_EQ(info["sessionId"], "s1");
  EXPECT_EQ(info["metadata"]["run"], "r1");

  const json adv = json::parse(advertise({{7, "/tf", "foxglove.FrameTransforms", "{\"type\":\"object\"}"}}));
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"][0], json({{"id", 7},
                                      {"topic", "/tf"},
                                      {"encoding", "json"},
                                      {"schemaName", "foxglove.FrameTransforms"},
                                      {"schema", "{\"type\":\"object\"}"},
                                      {"schemaEncoding", "jsonschema"}}));
  EXPECT_EQ(json::parse(unadvertise({3, 4})), json({{"op", "unadvertise"}, {"channelIds", {3, 4}}}));
  const json st = json::parse(status(StatusLevel::warning, "careful"));
  EXPECT_EQ(st, json({{"op", "status"}, {"level", 1}, {"message", "careful"}}));
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  auto m = parse_client_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":9,"channelId":1}]})");
  ASSERT_TRUE(std::holds_alternative<Subscribe>(m));
  const auto& s = std::get<Subscribe>(m).subscriptions;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0], (std::pair<std::uint32_t, std::uint32_t>{0, 3}));
  EXPECT_EQ(s[1], (std::pair<std::uint32_t, std::uint32_t>{9, 1}));
  auto u = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[4294967295]})");
  ASSERT_TRUE(std::holds_alternative<Unsubscribe>(u));
  EXPECT_EQ(std::get<Unsubscribe>(u).subscription_ids, std::vector<std::uint32_t>{4294967295u});
}

TEST(FoxgloveProtocol, ParsesClientAdvertise) {
  auto m = parse_client_text(
      R"({"op":"advertise","channels":[{"id":2,"topic":"/commands","encoding":"json","schemaName":"octosim.Command"}]})");
  ASSERT_TRUE(std::holds_alternative<ClientAdvertise>(m));
  const auto& c = std::get<ClientAdvertise>(m).channels;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].id, 2u);
  EXPECT_EQ(c[0].topic, "/commands");
  EXPECT_EQ(c[0].encoding, "json");
  EXPECT_EQ(c[0].schema_name, "octosim.Command");
  auto un = parse_client_text(R"({"op":"unadvertise","channelIds":[2]})");
  ASSERT_TRUE(std::holds_alternative<ClientUnadvertise>(un));
}

TEST(FoxgloveProtocol, TellsMalformedFromUnsupported) {
  for (const char* bad : {"[]", "{", "{\"op\":3}", "{}", R"({"op":"subscribe"})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":["1"]})",
                          R"({"op":"advertise","channels":[{"id":1,"encoding":"json"}]})"})
    EXPECT_TRUE(std::holds_alternative<Malformed>(parse_client_text(bad))) << bad;
  auto x = parse_client_text(R"({"op":"getParameters","parameterNames":[]})");
  ASSERT_TRUE(std::holds_alternative<Unsupported>(x));
  EXPECT_EQ(std::get<Unsupported>(x).op, "getParameters");
}

TEST(FoxgloveProtocol, ParsesClientMessageData) {
  const std::string bytes = std::string("\x01\x05\x00\x00\x01", 5) + "{\"command\":\"pause\"}";
  auto m = parse_client_binary(bytes);
  ASSERT_TRUE(std::holds_alternative<ClientMessageData>(m));
  EXPECT_EQ(std::get<ClientMessageData>(m).channel_id, 0x01000005u);
  EXPECT_EQ(std::get<ClientMessageData>(m).payload, "{\"command\":\"pause\"}");
  EXPECT_TRUE(std::holds_alternative<Malformed>(parse_client_binary("")));
  EXPECT_TRUE(std::holds_alternative<Malformed>(parse_client_binary(std::string("\x01\x05\x00", 3))));
  EXPECT_TRUE(
      std::holds_alternative<Unsupported>(parse_client_binary(std::string("\x02\x00\x00\x00\x00", 5))));
}

}  // namespace
}  // namespace octosim::foxglove
