#include "service/class_view.hpp"

#include <algorithm>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>

namespace octosim::service {

namespace {

store::ListQuery live_query(RunStatus status) {
  store::ListQuery q;
  q.status = status;
  q.limit = 1000;  // a class of 100 with room to spare; past it the view shows the oldest 1000
  q.with_config = false;
  return q;
}

}  // namespace

void class_tiles(RunService& service, double window, std::size_t max_points,
                 std::function<void(Outcome<std::vector<ClassTile>>)> reply) {
  service.list(live_query(RunStatus::running), [&service, window, max_points,
                                                reply = std::move(reply)](Outcome<RunPage> running) mutable {
    if (!running.ok()) return reply(running.problem());
    service.list(
        live_query(RunStatus::queued), [&service, window, max_points, reply = std::move(reply),
                                        running = std::move(running.value())](Outcome<RunPage> queued) {
          if (!queued.ok()) return reply(queued.problem());
          // The engine's word on what is live wins: the store learns a start or an end a little
          // later.
          std::map<std::string, store::RunRecord> records;
          for (const RunPage* page : std::initializer_list<const RunPage*>{&running, &queued.value()})
            for (const RunView& v : page->runs) records.emplace(v.record.id, v.record);
          std::vector<ClassTile> tiles;
          for (engine::LiveTrack& t : service.live_tracks(window, max_points)) {
            if (is_finished(t.status)) continue;
            auto it = records.find(t.id);
            if (it == records.end()) continue;  // submitted but not yet listed: the next poll has it
            tiles.push_back({std::move(it->second), std::move(t)});
          }
          std::sort(tiles.begin(), tiles.end(), [](const ClassTile& a, const ClassTile& b) {
            if (a.record.created_at != b.record.created_at) return a.record.created_at < b.record.created_at;
            return a.record.id < b.record.id;
          });
          reply(std::move(tiles));
        });
  });
}

void broadcast_command(RunService& service, const engine::Command& command,
                       std::function<void(std::vector<BroadcastAck>)> reply) {
  std::vector<std::string> ids;
  for (const engine::LiveTrack& t : service.live_tracks(0.0, 0))
    if (t.status == RunStatus::running) ids.push_back(t.id);
  if (ids.empty()) return reply({});
  struct Gather {
    std::mutex mu;
    std::vector<BroadcastAck> acks;
    std::size_t left;
    std::function<void(std::vector<BroadcastAck>)> reply;
  };
  auto g = std::make_shared<Gather>();
  g->acks.resize(ids.size());
  g->left = ids.size();
  g->reply = std::move(reply);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    g->acks[i].run = ids[i];
    service.command(
        ids[i], command,
        [g, i, name = std::string(engine::command_name(command.body))](Outcome<engine::CommandReply> r) {
          bool last = false;
          {
            std::lock_guard lock(g->mu);
            if (r.ok())
              g->acks[i].reply = r.value();
            else
              g->acks[i].reply = engine::CommandReply{{}, false, name, 0.0, r.problem().detail};
            last = --g->left == 0;
          }
          if (last) g->reply(std::move(g->acks));
        });
  }
}

}  // namespace octosim::service
