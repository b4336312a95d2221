#include "http/server.hpp"

#include <boost/asio/signal_set.hpp>
#include <condition_variable>
#include <stdexcept>
#include <thread>
#include <vector>

#include "foxglove/foxglove_feed.hpp"
#include "http/listener.hpp"
#include "http/session_shared.hpp"
#include "http/stream_session.hpp"

namespace octosim::http {

Shared::Shared(ServerOptions o, Api& a) : options(std::move(o)), api(a) {}
Shared::~Shared() = default;

// --- Server --------------------------------------------------------------------------------------

struct Server::Impl {
  Impl(ServerOptions o, Api& api)
      : ioc(std::max(1, o.io_threads)),
        shared(std::make_shared<Shared>(std::move(o), api)),
        signals(ioc, SIGINT, SIGTERM) {
    shared->foxglove = std::make_unique<foxglove::FoxgloveFeeds>(ioc.get_executor(), api.service());
  }

  net::io_context ioc;
  std::shared_ptr<Shared> shared;
  std::shared_ptr<Listener> listener;
  net::signal_set signals;
  std::vector<std::thread> threads;
  std::mutex stop_mutex;
  std::condition_variable stop_cv;
  bool stop_requested = false;
  bool stopped = false;
};

Server::Server(ServerOptions options, Api& api) : impl_(std::make_unique<Impl>(std::move(options), api)) {}

Server::~Server() {
  stop(std::chrono::milliseconds(0));
}

void Server::start() {
  const auto& o = impl_->shared->options;
  beast::error_code ec;
  const auto address = net::ip::make_address(o.host, ec);
  if (ec) throw std::runtime_error("bad --host " + o.host + ": " + ec.message());
  impl_->listener = std::make_shared<Listener>(impl_->ioc, impl_->shared);
  impl_->listener->open(tcp::endpoint(address, o.port));
  impl_->listener->run();
  impl_->signals.async_wait([this](beast::error_code e, int) {
    if (!e) request_stop();
  });
  for (int i = 0; i < std::max(1, o.io_threads); ++i)
    impl_->threads.emplace_back([this] { impl_->ioc.run(); });
}

std::uint16_t Server::port() const {
  return impl_->listener ? impl_->listener->port() : 0;
}

void Server::request_stop() {
  std::lock_guard lock(impl_->stop_mutex);
  impl_->stop_requested = true;
  impl_->stop_cv.notify_all();
}

void Server::wait_for_stop_signal() {
  std::unique_lock lock(impl_->stop_mutex);
  impl_->stop_cv.wait(lock, [&] { return impl_->stop_requested; });
}

void Server::stop(std::chrono::milliseconds grace) {
  if (impl_->stopped) return;
  impl_->stopped = true;
  auto& shared = *impl_->shared;
  shared.stopping = true;
  if (impl_->listener) impl_->listener->close();
  std::vector<std::shared_ptr<ClosableSession>> streams;
  {
    std::lock_guard lock(shared.mutex);
    for (auto& [p, w] : shared.streams)
      if (auto s = w.lock()) streams.push_back(std::move(s));
  }
  for (auto& s : streams) s->post_going_away();
  streams.clear();
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(shared.mutex);
      if (shared.streams.empty()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  beast::error_code ec;
  impl_->signals.cancel(ec);
  impl_->ioc.stop();
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
  impl_->threads.clear();
}

}  // namespace octosim::http
