#include "service/run_service.hpp"

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>

#include "config/run_config_json.hpp"
#include "engine/telemetry.hpp"
#include "store/run_id.hpp"

namespace octosim::service {

namespace {

Problem internal(const std::exception& e) {
  std::fprintf(stderr, "octosim service: %s\n", e.what());
  return {Refusal::internal, "internal", "internal error", {}, 0};
}

Problem queue_full(int retry_after_s) {
  return {Refusal::unavailable, "queue-full", "the run queue is full; retry later", {}, retry_after_s};
}

bool is_live(const std::optional<engine::RunSnapshot>& s) {
  return s && !is_finished(s->status);
}

}  // namespace

struct RunService::Executor {
  explicit Executor(int threads) : pool(static_cast<std::size_t>(std::max(1, threads))) {}
  boost::asio::thread_pool pool;
};

RunService::RunService(ServiceOptions options, engine::RunManager& engine, store::Store& store,
                       RunRecorder& recorder)
    : options_(std::move(options)),
      engine_(engine),
      store_(store),
      recorder_(recorder),
      executor_(std::make_unique<Executor>(options_.threads)) {}

RunService::~RunService() {
  // Streams waiting for a finish to commit post back to the executor from the writer's thread:
  // let every finish posted so far commit (and its waiters post) before the executor goes.
  // The engine, which posts finishes, is stopped before the service.
  store_.writer().flush();
  executor_->pool.join();
}

// Runs `work` on the executor; an exception it lets out is logged (the reply is the work's job).
template <class F>
void RunService::run(F&& work) {
  boost::asio::post(executor_->pool, [work = std::forward<F>(work)]() mutable {
    try {
      work();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "octosim service: %s\n", e.what());
    }
  });
}

void RunService::create(config::RunConfig cfg, Owner owner, Reply<CreatedRun> reply) {
  run([this, cfg = std::move(cfg), owner = std::move(owner), reply = std::move(reply)] {
    if (!engine_.can_accept(cfg)) return reply(queue_full(options_.retry_after_s));
    CreatedRun created;
    try {
      created.config = config::to_json(cfg);
      store::RunRecord rec;
      rec.id = store::new_run_id();
      rec.name = cfg.name;
      rec.scenario = cfg.scenario;
      rec.controller = created.config["controller"]["type"].get<std::string>();
      rec.config = created.config;
      rec.version = options_.version;
      rec.git_commit = options_.git_commit;
      rec.columns = engine::run_telemetry_columns(cfg);
      rec.owner_id = owner.id;
      rec.owner_name = owner.id.empty() ? std::string() : owner.name;
      created.id = rec.id;
      created.owner = {rec.owner_id, rec.owner_name};
      // Committed before the answer, so a GET right after the 201 finds the run.
      store_.writer()
          .submit([rec = std::move(rec)](store::RunRepository& repo) { return repo.create_run(rec); })
          .get();
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    const engine::SubmitResult sr = engine_.submit(created.id, cfg);
    if (sr == engine::SubmitResult::accepted) return reply(std::move(created));
    store_.writer().post([id = created.id](store::RunRepository& repo) {
      store::RunFinish f;
      f.status = RunStatus::failed;
      f.reason = "not started: the run queue was full";
      repo.finish_run(id, f);
      repo.delete_run(id);
    });
    if (sr == engine::SubmitResult::queue_full) return reply(queue_full(options_.retry_after_s));
    reply(Problem{Refusal::internal, "internal", "the run could not be started", {}, 0});
  });
}

void RunService::owner(std::string id, Reply<Owner> reply) {
  run([this, id = std::move(id), reply = std::move(reply)] {
    std::optional<std::pair<std::string, std::string>> o;
    try {
      o = store_.readers().with([&](store::RunRepository& repo) { return repo.get_owner(id); });
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    if (!o) return reply(run_not_found());
    reply(Owner{std::move(o->first), std::move(o->second)});
  });
}

void RunService::get(std::string id, Reply<RunDetail> reply) {
  run([this, id = std::move(id), reply = std::move(reply)] {
    RunDetail d;
    try {
      const bool found = store_.readers().with([&](store::RunRepository& repo) {
        auto r = repo.get_run(id);
        if (!r) return false;
        d.run.record = std::move(*r);
        d.events = repo.events(id);
        return true;
      });
      if (!found) return reply(run_not_found());
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    if (!is_finished(d.run.record.status)) {
      d.run.live = engine_.snapshot(id);
      if (d.run.live && d.run.live->events.size() >= d.events.size()) {
        d.events.clear();
        for (const auto& e : d.run.live->events) d.events.push_back(to_event_record(e));
      }
    }
    reply(std::move(d));
  });
}

void RunService::list(store::ListQuery query, Reply<RunPage> reply) {
  run([this, query = std::move(query), reply = std::move(reply)]() mutable {
    query.with_config = false;
    query.raw_metrics = true;  // parsed by the caller only for runs it has not seen finished
    RunPage page;
    try {
      store::ListPage p =
          store_.readers().with([&](store::RunRepository& repo) { return repo.list_runs(query); });
      page.next_cursor = std::move(p.next_cursor);
      page.runs.reserve(p.runs.size());
      for (auto& r : p.runs) {
        RunView v{std::move(r), std::nullopt};
        if (!is_finished(v.record.status)) v.live = engine_.snapshot(v.record.id);
        // A live run's event counts are its snapshot's when the snapshot has at least the
        // stored events (the recorder writes them a little after they happen), as get() does
        // with the events themselves; a finished run's are the store's.
        if (v.live) {
          std::int64_t stored = 0;
          for (const auto& [kind, n] : v.record.event_counts) stored += n;
          if (static_cast<std::int64_t>(v.live->events.size()) >= stored) {
            v.record.event_counts.clear();
            for (const auto& e : v.live->events) ++v.record.event_counts[e.kind];
          }
        }
        page.runs.push_back(std::move(v));
      }
    } catch (const std::invalid_argument&) {
      return reply(Problem{Refusal::invalid,
                           "bad-parameter",
                           "query parameter cursor: is not a cursor of this server",
                           {config::FieldError::of_parameter("cursor", "is not a cursor of this server")},
                           0});
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    reply(std::move(page));
  });
}

void RunService::compare(std::vector<std::string> ids, Reply<std::vector<store::RunRecord>> reply) {
  run([this, ids = std::move(ids), reply = std::move(reply)] {
    std::vector<config::FieldError> missing;
    std::vector<store::RunRecord> records;
    try {
      store_.readers().with([&](store::RunRepository& repo) {
        for (std::size_t i = 0; i < ids.size(); ++i) {
          std::optional<store::RunRecord> r;
          if (store::is_valid_run_id(ids[i])) r = repo.get_run(ids[i]);
          if (!r)
            missing.push_back(config::FieldError::of_parameter(
                "ids", "ids[" + std::to_string(i) + "]: no run with this id"));
          else
            records.push_back(std::move(*r));
        }
      });
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    if (!missing.empty())
      return reply(
          Problem{Refusal::not_found, "run-not-found", "some runs do not exist", std::move(missing), 0});
    reply(std::move(records));
  });
}

void RunService::events(std::string id, Reply<std::vector<store::EventRecord>> reply) {
  get(std::move(id), [reply = std::move(reply)](Outcome<RunDetail> d) {
    if (!d.ok()) return reply(d.problem());
    reply(std::move(d.value().events));
  });
}

void RunService::cancel(std::string id, Reply<RunStatus> reply) {
  run([this, id = std::move(id), reply = std::move(reply)] {
    const auto before = engine_.snapshot(id);
    if (engine_.cancel(id)) return reply(before ? before->status : RunStatus::running);
    std::optional<RunStatus> status;
    try {
      status = store_.readers().with([&](store::RunRepository& repo) { return repo.get_status(id); });
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    if (!status) return reply(run_not_found());
    reply(Problem{
        Refusal::conflict, "run-finished", std::string("the run is already ") + to_string(*status), {}, 0});
  });
}

void RunService::remove(std::string id, Reply<bool> reply) {
  run([this, id = std::move(id), reply = std::move(reply)] {
    const Problem live{Refusal::conflict, "run-live", "the run is still live: cancel it first", {}, 0};
    if (is_live(engine_.snapshot(id))) return reply(live);
    store::DeleteResult d;
    try {
      d = store_.writer().submit([id](store::RunRepository& repo) { return repo.delete_run(id); }).get();
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    switch (d) {
      case store::DeleteResult::deleted:
        return reply(true);
      case store::DeleteResult::not_found:
        return reply(run_not_found());
      case store::DeleteResult::not_finished:
        return reply(live);
    }
  });
}

void RunService::command(std::string id, engine::Command cmd, Reply<engine::CommandReply> reply) {
  const Problem not_live{
      Refusal::conflict, "run-not-live", "the run is not live: commands go to queued or running runs", {}, 0};
  if (is_live(engine_.snapshot(id))) {
    auto shared = std::make_shared<Reply<engine::CommandReply>>(std::move(reply));
    const bool sent =
        engine_.command(id, std::move(cmd), [shared](const engine::CommandReply& r) { (*shared)(r); });
    if (sent) return;
    reply = std::move(*shared);
  }
  run([this, id = std::move(id), reply = std::move(reply), not_live] {
    bool exists = false;
    try {
      exists =
          store_.readers().with([&](store::RunRepository& repo) { return repo.get_status(id).has_value(); });
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    reply(exists ? not_live : run_not_found());
  });
}

void RunService::open_telemetry(std::string id, store::TelemetryQuery query,
                                Reply<std::shared_ptr<TelemetryPull>> reply) {
  run([this, id = std::move(id), query, reply = std::move(reply)] {
    auto pull = std::make_shared<TelemetryPull>();
    try {
      auto rec = store_.readers().with([&](store::RunRepository& repo) { return repo.get_run(id); });
      if (!rec) return reply(run_not_found());
      pull->run_id_ = id;
      pull->columns_ = std::move(rec->columns);
      pull->query_ = query;
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    reply(std::move(pull));
  });
}

void RunService::pull(std::shared_ptr<TelemetryPull> p, RowsBatch batch) {
  run([this, p = std::move(p), batch = std::move(batch)] {
    store::TelemetryChunk rows;
    try {
      rows = store_.readers().with([&](store::RunRepository& repo) {
        return repo.read_telemetry_page(p->run_id_, p->query_, p->position_, options_.telemetry_batch_rows);
      });
    } catch (const std::exception& e) {
      return batch(internal(e), true);
    }
    const bool last = p->position_.done;
    batch(std::move(rows), last);
  });
}

void RunService::open_stream(std::string id, std::shared_ptr<engine::StreamSubscriber> viewer,
                             Reply<OpenedStream> reply) {
  run([this, id = std::move(id), viewer = std::move(viewer), reply = std::move(reply)] {
    if (engine_.subscribe(id, viewer)) return reply(OpenedStream{true, std::nullopt});
    // Not live: finished (or finishing: its finish is on its way to the store; wait for the
    // commit, then read it).
    recorder_.when_settled(id,
                           [this, id, reply] { run([this, id, reply] { read_stored_stream(id, reply); }); });
  });
}

void RunService::read_stored_stream(const std::string& id, const Reply<OpenedStream>& reply) {
  OpenedStream out;
  try {
    const bool found = store_.readers().with([&](store::RunRepository& repo) {
      auto run = repo.get_run(id);
      if (!run) return false;
      store::TelemetryQuery q;
      const std::int64_t limit = std::max(1, options_.history_rows);
      q.every =
          static_cast<std::size_t>(std::max<std::int64_t>(1, (run->telemetry_rows + limit - 1) / limit));
      StoredStream s{std::move(*run), repo.read_telemetry(id, q), repo.events(id)};
      out.stored = std::move(s);
      return true;
    });
    if (!found) return reply(run_not_found());
  } catch (const std::exception& e) {
    return reply(internal(e));
  }
  reply(std::move(out));
}

void RunService::close_stream(const std::string& id, const engine::StreamSubscriber* viewer) {
  engine_.unsubscribe(id, viewer);
}

std::optional<double> RunService::stream_internals(const std::string& id,
                                                   const engine::StreamSubscriber* viewer,
                                                   std::optional<control::Axis> axis) {
  if (!engine_.set_internals(id, viewer, axis)) return std::nullopt;
  const auto s = engine_.snapshot(id);
  return s ? s->sim_time : 0.0;
}

namespace {

Problem bad_t(const std::string& why) {
  return {Refusal::invalid,
          "bad-parameter",
          "query parameter t: " + why,
          {config::FieldError::of_parameter("t", why)},
          0};
}

Problem not_reproduced(const std::string& why) {
  return {Refusal::conflict, "not-reproducible", "the re-flight of the stored config " + why, {}, 0};
}

std::string seconds(double t) {
  return config::shortest(t) + " s";
}

}  // namespace

std::unique_ptr<engine::ReflightCursor> RunService::take_cursor(const std::string& id, long long step) {
  std::lock_guard lock(cursors_mu_);
  for (auto it = cursors_.begin(); it != cursors_.end(); ++it) {
    if (it->first == id && it->second->last_step() <= step) {
      auto cursor = std::move(it->second);
      cursors_.erase(it);
      return cursor;
    }
  }
  return nullptr;
}

void RunService::keep_cursor(const std::string& id, std::unique_ptr<engine::ReflightCursor> cursor) {
  std::lock_guard lock(cursors_mu_);
  cursors_.emplace_front(id, std::move(cursor));
  if (cursors_.size() > kCursors) cursors_.pop_back();
}

void RunService::internals(std::string id, control::Axis axis, double t, Reply<RunInternals> reply) {
  run([this, id = std::move(id), axis, t, reply = std::move(reply)] {
    RunInternals out;
    try {
      auto rec = store_.readers().with([&](store::RunRepository& repo) { return repo.get_run(id); });
      if (!rec) return reply(run_not_found());
      const config::ParseResult parsed = config::parse_run_config(rec->config);
      if (!parsed.ok()) throw std::runtime_error("the stored config of " + id + " does not parse");
      const config::RunConfig& cfg = *parsed.config;
      const double dt = cfg.dt_control;
      // The last control step the run computed: a finished run's from its end, a live run's
      // from where it is now.
      long long last_step = 0;
      if (is_finished(rec->status)) {
        if (!(t >= 0.0 && t <= rec->sim_time + 0.5 * dt))
          return reply(bad_t("must be in [0, " + seconds(rec->sim_time) + "], the run's end"));
        last_step = std::llround(rec->sim_time / dt) - 1;
      } else {
        if (!(t >= 0.0 && t <= cfg.duration + 0.5 * dt))
          return reply(bad_t("must be in [0, " + seconds(cfg.duration) + "], the run's duration"));
        const auto live = engine_.snapshot(id);
        const double reached = live ? live->sim_time : rec->sim_time;
        last_step = std::llround(reached / dt) - 1;
        if (engine::step_at(cfg, t) > last_step)
          return reply(Problem{Refusal::conflict,
                               "not-reached",
                               "the run is live and has not reached t = " + seconds(t) + " yet (it is at " +
                                   seconds(reached) + ")",
                               {},
                               0});
      }
      if (last_step < 0) return reply(bad_t("the run computed no control step"));
      const long long step = std::clamp(engine::step_at(cfg, t), 0LL, last_step);
      std::unique_ptr<engine::ReflightCursor> cursor = take_cursor(id, step);
      if (!cursor) cursor = std::make_unique<engine::ReflightCursor>(cfg);
      const engine::Reflight flight = cursor->fly_to(step, axis);
      keep_cursor(id, std::move(cursor));
      if (!flight.reached)
        return reply(not_reproduced("ended (" + std::string(to_string(flight.outcome.status)) + ") at " +
                                    seconds(flight.outcome.t) + ", before t"));
      if (!flight.has_snapshot) throw std::runtime_error("the controller shows no internals");
      out.snapshot = flight.snapshot;
      if (flight.row) {
        const double row_t = flight.row->v[0];
        store::TelemetryQuery q;
        q.t_from = q.t_to = row_t;
        const store::TelemetryChunk stored =
            store_.readers().with([&](store::RunRepository& repo) { return repo.read_telemetry(id, q); });
        if (stored.n_rows() > 0) {
          const auto row = stored.row(0);
          const auto n = static_cast<std::size_t>(flight.row->size);
          if (row.size() != n || std::memcmp(row.data(), flight.row->v.data(), n * sizeof(double)) != 0)
            return reply(
                not_reproduced("does not reproduce the stored telemetry row at t = " + seconds(row_t) +
                               " (live commands, such as setpoints, gusts, faults and mass changes, "
                               "change a run and are not replayed)"));
          out.checked_row_t = row_t;
        }
      }
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    reply(std::move(out));
  });
}

void RunService::status_counts(Reply<StatusCounts> reply) {
  run([this, reply = std::move(reply)] {
    StatusCounts c;
    try {
      c.runs = store_.readers().with([](store::RunRepository& repo) { return repo.count_by_status(); });
    } catch (const std::exception& e) {
      return reply(internal(e));
    }
    c.writer = store_.writer().stats();
    reply(std::move(c));
  });
}

}  // namespace octosim::service
