#pragma once
/// What every WebSocket session of ours (StreamSession, FoxgloveSession) does at the upgrade:
/// the options it accepts with, or an HTTP problem answer instead. Internal to http/.

#include <memory>
#include <string>

#include "http/session_shared.hpp"

namespace octosim::http {

using WsStream = websocket::stream<beast::tcp_stream>;

/// Before async_accept: no timeout on the TCP stream (Beast's server timeouts and pings take
/// over), SO_SNDBUF bounded by ws_send_buffer, messages from the client bounded by
/// ws_message_limit, no compression, `Server: octosim`, and `subprotocol` answered when not empty.
void prepare_accept(WsStream& ws, const ServerOptions& options, const std::string& subprotocol = "");

/// An application/problem+json answer instead of the upgrade (no such run, the server stopping,
/// ...); the socket is shut down once it is written. `keep` (the session) lives until then.
void refuse_upgrade(WsStream& ws, unsigned http_version, int status, std::string detail,
                    const ServerOptions& options, std::shared_ptr<void> keep);

}  // namespace octosim::http
