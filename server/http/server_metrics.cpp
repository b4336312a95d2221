#include "http/server_metrics.hpp"

namespace octosim::http {

void ServerMetrics::append_prometheus(std::string& out) const {
  out += "# HELP octosim_http_requests_total HTTP responses sent, by status code.\n";
  out += "# TYPE octosim_http_requests_total counter\n";
  for (int code = 100; code < 600; ++code) {
    const auto n = requests(code);
    if (n)
      out += "octosim_http_requests_total{code=\"" + std::to_string(code) + "\"} " + std::to_string(n) + "\n";
  }
  out += "# HELP octosim_websocket_clients WebSocket viewers connected now.\n";
  out += "# TYPE octosim_websocket_clients gauge\n";
  out += "octosim_websocket_clients " + std::to_string(ws_clients()) + "\n";
  out += "# HELP octosim_websocket_connections_total WebSocket viewers accepted since start.\n";
  out += "# TYPE octosim_websocket_connections_total counter\n";
  out += "octosim_websocket_connections_total " + std::to_string(ws_total()) + "\n";
  out += "# HELP octosim_websocket_messages_sent_total WebSocket messages written to viewers.\n";
  out += "# TYPE octosim_websocket_messages_sent_total counter\n";
  out += "octosim_websocket_messages_sent_total " + std::to_string(sent()) + "\n";
  out += "# HELP octosim_websocket_dropped_frames_total Frames dropped for viewers that read too slowly.\n";
  out += "# TYPE octosim_websocket_dropped_frames_total counter\n";
  out += "octosim_websocket_dropped_frames_total " + std::to_string(dropped()) + "\n";
}

}  // namespace octosim::http
