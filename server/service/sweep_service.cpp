#include "service/sweep_service.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "sweep/sweep_merge.hpp"
#include "sweep/sweep_repository.hpp"

namespace octosim::service {

namespace {

namespace fs = std::filesystem;

Problem internal(const std::exception& e) {
  std::fprintf(stderr, "octosim sweeps: %s\n", e.what());
  return {Refusal::internal, "internal", "internal error", {}, 0};
}

Problem sweep_not_found() {
  return {Refusal::not_found, "sweep-not-found", "no sweep with this id", {}, 0};
}

Problem invalid(std::string code, std::string detail, std::vector<config::FieldError> fields = {}) {
  return {Refusal::invalid, std::move(code), std::move(detail), std::move(fields), 0};
}

constexpr std::int64_t kCsvFlightsPerPiece = 1000;

std::optional<int> metric_index(const sweep::SweepPlan& plan, const std::string& name) {
  const auto& m = plan.spec().metrics;
  auto it = std::find(m.begin(), m.end(), name);
  if (it == m.end()) return std::nullopt;
  return static_cast<int>(it - m.begin());
}

/// A query parameter the sweep refuses: its name in fields[0].pointer, why in its detail.
Problem bad_parameter(const std::string& param, const std::string& why) {
  return invalid("invalid-parameter", param + ": " + why, {{param, why}});
}

Problem unknown_metric(const std::string& param, const sweep::SweepPlan& plan) {
  return bad_parameter(param,
                       "must be one of the sweep's metrics: " + nlohmann::json(plan.spec().metrics).dump());
}

Problem unknown_controller(const sweep::SweepPlan& plan, const std::string& given) {
  return bad_parameter("controller", "must be one of the sweep's controllers, by name or index: " +
                                         plan.controller_list() + "; got \"" + given.substr(0, 40) + "\"");
}

}  // namespace

struct SweepService::Impl {
  struct Job {
    std::string id;
    sweep::SweepPlan plan;
  };
  struct Active {
    std::string id;
    std::atomic<bool> cancel{false};
    std::optional<sweep::SweepProgress> progress;  // the runner's latest
  };

  Impl(const SweepServiceOptions& o, engine::RunManager& e, store::Store& s)
      : options(o), engine(e), store(s), pool(static_cast<std::size_t>(std::max(1, o.threads))) {}

  const SweepServiceOptions& options;
  engine::RunManager& engine;
  store::Store& store;
  boost::asio::thread_pool pool;

  std::mutex mu;  // guards what follows
  std::condition_variable changed;
  std::deque<Job> queue;
  std::shared_ptr<Active> active;
  bool stopping = false;
  std::thread flyer;

  template <class F>
  void run(F&& work) {
    boost::asio::post(pool, [work = std::forward<F>(work)]() mutable {
      try {
        work();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "octosim sweeps: %s\n", e.what());
      }
    });
  }

  /// Replies with `f()`, an Outcome, computed on the executor; an exception is an internal error.
  template <class T, class F>
  void answer(Reply<T> reply, F f) {
    run([reply = std::move(reply), f = std::move(f)]() mutable {
      try {
        reply(f());
      } catch (const std::exception& e) {
        reply(internal(e));
      }
    });
  }

  template <class F>
  auto read(F&& f) {
    return store.readers().with([&](store::RunRepository& r) {
      sweep::SweepRepository repo(r.database());
      return f(repo);
    });
  }

  template <class F>
  auto write(F f) {
    return store.writer()
        .submit([f = std::move(f)](store::RunRepository& r) mutable {
          sweep::SweepRepository repo(r.database());
          return f(repo);
        })
        .get();
  }

  /// Flies the queued sweeps one after the other until stop().
  void fly_loop() {
    for (;;) {
      std::optional<Job> next;
      std::shared_ptr<Active> mine;
      {
        std::unique_lock lock(mu);
        changed.wait(lock, [&] { return stopping || !queue.empty(); });
        if (stopping) return;
        next.emplace(std::move(queue.front()));
        queue.pop_front();
        mine = std::make_shared<Active>();
        mine->id = next->id;
        active = mine;
      }
      const Job& job = *next;
      sweep::RunnerOptions ro;
      ro.workers = std::max(1, options.workers);
      ro.cancel = &mine->cancel;
      ro.version = options.version;
      ro.git_commit = options.git_commit;
      ro.progress = [this, mine](const sweep::SweepProgress& p) {
        std::lock_guard lock(mu);
        mine->progress = p;
      };
      ro.post_chain = [this](std::function<engine::ChainStep(bool)> step) {
        return engine.run_chain(std::move(step));
      };
      sweep::RunSummary summary;
      try {
        summary = sweep::run_sweep(job.plan, job.id, store.writer(), ro);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "octosim sweeps: sweep %s: %s\n", job.id.c_str(), e.what());
        summary.status = RunStatus::failed;
      }
      bool requeue = false;
      {
        std::lock_guard lock(mu);
        requeue = stopping && summary.status == RunStatus::cancelled && !user_cancelled.count(job.id);
        user_cancelled.erase(job.id);
      }
      if (requeue) {
        // Interrupted by the server stopping, not by anyone's cancel: it resumes at next start.
        try {
          write(
              [id = job.id](sweep::SweepRepository& repo) { return repo.set_status(id, RunStatus::queued); });
        } catch (const std::exception& e) {
          std::fprintf(stderr, "octosim sweeps: sweep %s: %s\n", job.id.c_str(), e.what());
        }
      }
      std::lock_guard lock(mu);
      active.reset();
      changed.notify_all();
    }
  }
  std::set<std::string> user_cancelled;  // guarded by mu

  /// The progress of a stored sweep, with what is live about it.
  SweepProgressView progress_of(sweep::SweepRepository& repo, const sweep::SweepRecord& rec, bool cases) {
    // What is live about it first: the runner's progress counts its cases already, so the
    // store need not count them again for a flying sweep.
    bool flying = false;
    std::optional<sweep::SweepProgress> live;
    int queue_position = 0;
    {
      std::lock_guard lock(mu);
      if (active && active->id == rec.id) {
        flying = true;
        live = active->progress;
      } else {
        for (std::size_t i = 0; i < queue.size(); ++i)
          if (queue[i].id == rec.id) queue_position = static_cast<int>(i) + 1;
      }
    }
    SweepProgressView v = stored_progress(repo, rec, cases && !live);
    v.status = flying ? RunStatus::running : queue_position > 0 ? RunStatus::queued : rec.status;
    v.queue_position = queue_position;
    if (live) {
      v.flights_done = std::max(v.flights_done, live->flights_done);
      v.cases_done = std::max(v.cases_done, live->cases_done);
      v.rate = live->rate;
      v.elapsed_s = live->elapsed_s;
      if (live->rate > 0) v.eta_s = static_cast<double>(v.flights_total - v.flights_done) / live->rate;
    }
    return v;
  }

  std::optional<sweep::SweepPlan> plan_of(const sweep::SweepRecord& rec) {
    {
      std::lock_guard lock(mu);
      for (const Job& j : queue)
        if (j.id == rec.id) return j.plan;
    }
    return sweep::stored_plan(rec);
  }
};

SweepService::SweepService(SweepServiceOptions options, engine::RunManager& engine, store::Store& store)
    : options_(std::move(options)) {
  impl_ = std::make_unique<Impl>(options_, engine, store);
}

SweepService::~SweepService() {
  stop();
}

void SweepService::start() {
  // What a previous process left: queued or running, oldest first (list_sweeps is newest first).
  std::vector<sweep::SweepRecord> left = impl_->read([](sweep::SweepRepository& repo) {
    std::vector<sweep::SweepRecord> out;
    for (auto& s : repo.list_sweeps())
      if ((s.status == RunStatus::queued || s.status == RunStatus::running) && s.shard_count == 1)
        out.push_back(std::move(s));
    return out;
  });
  std::vector<Impl::Job> resumed;
  for (auto it = left.rbegin(); it != left.rend(); ++it) {
    try {
      resumed.push_back({it->id, sweep::stored_plan(*it)});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "octosim sweeps: sweep %s cannot resume: %s\n", it->id.c_str(), e.what());
      const std::string id = it->id, why = e.what();
      impl_->write([id, why](sweep::SweepRepository& repo) {
        return repo.set_status(id, RunStatus::failed, "cannot resume: " + why);
      });
    }
  }
  std::lock_guard lock(impl_->mu);
  if (impl_->flyer.joinable()) return;
  impl_->stopping = false;
  for (auto& j : resumed) impl_->queue.push_back(std::move(j));
  impl_->flyer = std::thread([this] { impl_->fly_loop(); });
}

void SweepService::stop() {
  {
    std::lock_guard lock(impl_->mu);
    impl_->stopping = true;
    if (impl_->active) impl_->active->cancel.store(true);
    impl_->changed.notify_all();
  }
  if (impl_->flyer.joinable()) impl_->flyer.join();
  impl_->pool.join();
}

void SweepService::create(nlohmann::json doc, Owner owner, Reply<CreatedSweep> reply) {
  impl_->run([this, doc = std::move(doc), owner = std::move(owner), reply = std::move(reply)] {
    sweep::SweepLimits limits;
    limits.hard_max_cases = options_.max_cases;
    sweep::PlanResult loaded = sweep::load_sweep(doc, limits);
    if (!loaded.ok()) {
      std::string detail;
      for (const auto& e : loaded.errors) detail += (detail.empty() ? "" : "; ") + e.message();
      return reply(invalid("invalid-sweep", detail, std::move(loaded.errors)));
    }
    {
      std::lock_guard lock(impl_->mu);
      if (impl_->stopping)
        return reply(Problem{Refusal::unavailable, "stopping", "the server is stopping", {}, 2});
      if (static_cast<int>(impl_->queue.size()) >= options_.max_queued)
        return reply(Problem{
            Refusal::unavailable,
            "sweep-queue-full",
            "the sweep queue is full (" + std::to_string(options_.max_queued) + " waiting); retry later",
            {},
            30});
    }
    try {
      sweep::SweepRecord rec =
          sweep::new_sweep_record(*loaded.plan, {}, options_.version, options_.git_commit);
      rec.owner_id = owner.id;
      rec.owner_name = owner.id.empty() ? std::string() : owner.name;
      rec.id = impl_->write([rec](sweep::SweepRepository& repo) { return repo.create_sweep(rec); });
      CreatedSweep created;
      created.sweep.record =
          impl_->read([&](sweep::SweepRepository& repo) { return *repo.get_sweep(rec.id); });
      {
        std::lock_guard lock(impl_->mu);
        impl_->queue.push_back({rec.id, *loaded.plan});
        created.sweep.progress.queue_position = static_cast<int>(impl_->queue.size());
        impl_->changed.notify_all();
      }
      created.sweep.progress.status = RunStatus::queued;
      created.sweep.progress.flights_total = rec.shard_flights;
      created.sweep.progress.cases_total = rec.n_cases;
      reply(std::move(created));
    } catch (const std::exception& e) {
      reply(internal(e));
    }
  });
}

void SweepService::list(Reply<std::vector<SweepView>> reply) {
  impl_->answer(std::move(reply), [this]() -> Outcome<std::vector<SweepView>> {
    return impl_->read([&](sweep::SweepRepository& repo) {
      std::vector<SweepView> out;
      for (auto& rec : repo.list_sweeps()) {
        SweepView v;
        v.progress = impl_->progress_of(repo, rec, false);
        v.record = std::move(rec);
        out.push_back(std::move(v));
      }
      return out;
    });
  });
}

void SweepService::get(std::string id, bool with_aggregates, std::string worst_by, std::size_t worst_n,
                       Reply<SweepDetail> reply) {
  impl_->answer(std::move(reply),
                [this, id = std::move(id), with_aggregates, worst_by = std::move(worst_by), worst_n]() {
                  return impl_->read([&](sweep::SweepRepository& repo) -> Outcome<SweepDetail> {
                    auto rec = repo.get_sweep(id);
                    if (!rec) return sweep_not_found();
                    SweepDetail d;
                    d.sweep.progress = impl_->progress_of(repo, *rec, true);
                    d.plan = impl_->plan_of(*rec);
                    if (with_aggregates) {
                      sweep::AggregateOptions a;
                      a.worst_n = worst_n;
                      if (!worst_by.empty()) {
                        auto m = metric_index(*d.plan, worst_by);
                        if (!m) return unknown_metric("worst_by", *d.plan);
                        a.worst_metric = *m;
                      }
                      d.aggregates = sweep::aggregate_sweep(repo, *rec, *d.plan, a);
                    }
                    d.sweep.record = std::move(*rec);
                    return d;
                  });
                });
}

void SweepService::progress(std::string id, Reply<SweepProgressView> reply) {
  impl_->answer(std::move(reply), [this, id = std::move(id)]() {
    return impl_->read([&](sweep::SweepRepository& repo) -> Outcome<SweepProgressView> {
      auto rec = repo.get_sweep(id);
      if (!rec) return sweep_not_found();
      return impl_->progress_of(repo, *rec, true);
    });
  });
}

void SweepService::flights(std::string id, sweep::FlightQuery query, std::string sort_by,
                           std::string controller, Reply<FlightPageView> reply) {
  impl_->answer(std::move(reply), [this, id = std::move(id), query, sort_by = std::move(sort_by),
                                   controller = std::move(controller)]() mutable {
    return impl_->read([&](sweep::SweepRepository& repo) -> Outcome<FlightPageView> {
      auto rec = repo.get_sweep(id);
      if (!rec) return sweep_not_found();
      FlightPageView v;
      v.plan = impl_->plan_of(*rec);
      if (!controller.empty()) {
        query.controller = v.plan->controller_index(controller);
        if (!query.controller) return unknown_controller(*v.plan, controller);
      }
      if (!sort_by.empty()) {
        auto m = metric_index(*v.plan, sort_by);
        if (!m) return unknown_metric("sort", *v.plan);
        query.sort_metric = *m;
      }
      v.page = repo.page_flights(id, v.plan->spec().metrics, query);
      return v;
    });
  });
}

void SweepService::flight(std::string id, std::int64_t case_index, std::string controller,
                          Reply<FlightView> reply) {
  impl_->answer(
      std::move(reply), [this, id = std::move(id), case_index, controller = std::move(controller)]() {
        return impl_->read([&](sweep::SweepRepository& repo) -> Outcome<FlightView> {
          auto rec = repo.get_sweep(id);
          if (!rec) return sweep_not_found();
          FlightView v;
          v.plan = impl_->plan_of(*rec);
          const std::optional<int> c = v.plan->controller_index(controller);
          if (!c)
            return Problem{Refusal::not_found,
                           "flight-not-found",
                           "the sweep's controllers are " + v.plan->controller_list() + "; got \"" +
                               controller.substr(0, 40) + "\"",
                           {},
                           0};
          auto f = repo.get_flight(id, case_index, *c, v.plan->spec().metrics);
          if (!f)
            return Problem{Refusal::not_found,
                           "flight-not-found",
                           "case " + std::to_string(case_index) + " has no recorded flight of controller " +
                               v.plan->controller_label(*c) + " (" + std::to_string(*c) + ")",
                           {},
                           0};
          v.flight = std::move(*f);
          return v;
        });
      });
}

void SweepService::owner(std::string id, Reply<Owner> reply) {
  impl_->answer(std::move(reply), [this, id = std::move(id)]() -> Outcome<Owner> {
    auto rec = impl_->read([&](sweep::SweepRepository& repo) { return repo.get_sweep(id); });
    if (!rec) return sweep_not_found();
    return Owner{rec->owner_id, rec->owner_name};
  });
}

void SweepService::cancel(std::string id, Reply<RunStatus> reply) {
  impl_->run([this, id = std::move(id), reply = std::move(reply)] {
    try {
      {
        std::unique_lock lock(impl_->mu);
        if (impl_->active && impl_->active->id == id) {
          impl_->user_cancelled.insert(id);
          impl_->active->cancel.store(true);
          return reply(RunStatus::running);
        }
        auto it = std::find_if(impl_->queue.begin(), impl_->queue.end(),
                               [&](const Impl::Job& j) { return j.id == id; });
        if (it != impl_->queue.end()) {
          impl_->queue.erase(it);
          lock.unlock();
          impl_->write(
              [id](sweep::SweepRepository& repo) { return repo.set_status(id, RunStatus::cancelled); });
          return reply(RunStatus::queued);
        }
      }
      auto rec = impl_->read([&](sweep::SweepRepository& repo) { return repo.get_sweep(id); });
      if (!rec) return reply(sweep_not_found());
      reply(Problem{Refusal::conflict,
                    "sweep-finished",
                    std::string("the sweep is already ") + octosim::to_string(rec->status),
                    {},
                    0});
    } catch (const std::exception& e) {
      reply(internal(e));
    }
  });
}

void SweepService::remove(std::string id, Reply<bool> reply) {
  impl_->run([this, id = std::move(id), reply = std::move(reply)] {
    try {
      {
        std::lock_guard lock(impl_->mu);
        const bool live = (impl_->active && impl_->active->id == id) ||
                          std::any_of(impl_->queue.begin(), impl_->queue.end(),
                                      [&](const Impl::Job& j) { return j.id == id; });
        if (live)
          return reply(Problem{
              Refusal::conflict, "sweep-live", "the sweep is queued or running: cancel it first", {}, 0});
      }
      const bool removed = impl_->write([id](sweep::SweepRepository& repo) { return repo.delete_sweep(id); });
      if (!removed) return reply(sweep_not_found());
      reply(true);
    } catch (const std::exception& e) {
      reply(internal(e));
    }
  });
}

void SweepService::open_csv(std::string id, Reply<std::shared_ptr<SweepCsvPull>> reply) {
  impl_->answer(std::move(reply), [this, id = std::move(id)]() -> Outcome<std::shared_ptr<SweepCsvPull>> {
    auto rec = impl_->read([&](sweep::SweepRepository& repo) { return repo.get_sweep(id); });
    if (!rec) return sweep_not_found();
    auto pull = std::make_shared<SweepCsvPull>();
    pull->sweep_id = id;
    pull->plan = impl_->plan_of(*rec);
    return pull;
  });
}

void SweepService::pull_csv(std::shared_ptr<SweepCsvPull> pull,
                            std::function<void(Outcome<std::string>, bool last)> piece) {
  impl_->run([this, pull = std::move(pull), piece = std::move(piece)] {
    try {
      std::string out;
      if (!pull->header_sent) {
        out = sweep::csv_header(*pull->plan);
        pull->header_sent = true;
      }
      const int n_ctrl = pull->plan->n_controllers();
      sweep::FlightQuery q;
      q.from_case = pull->next_case;
      q.limit = static_cast<int>(kCsvFlightsPerPiece);
      sweep::FlightPage page = impl_->read([&](sweep::SweepRepository& repo) {
        return repo.page_flights(pull->sweep_id, pull->plan->spec().metrics, q);
      });
      const bool full = static_cast<std::int64_t>(page.flights.size()) == kCsvFlightsPerPiece;
      std::int64_t until = std::numeric_limits<std::int64_t>::max();
      // A full page may end inside a case: that case comes whole in the next piece.
      if (full && n_ctrl > 1) until = page.flights.back().case_index;
      for (const auto& f : page.flights) {
        if (f.case_index >= until) break;
        sweep::append_csv_row(out, *pull->plan, f);
        pull->next_case = f.case_index + 1;
      }
      if (full && until != std::numeric_limits<std::int64_t>::max()) pull->next_case = until;
      piece(std::move(out), !full);
    } catch (const std::exception& e) {
      piece(internal(e), true);
    }
  });
}

void SweepService::import(std::string bytes, Reply<ImportedSweep> reply) {
  impl_->run([this, bytes = std::move(bytes), reply = std::move(reply)] {
    static constexpr char kMagic[] = "SQLite format 3";  // with its NUL: the file's first 16 bytes
    if (bytes.size() < 100 || bytes.compare(0, sizeof kMagic, std::string(kMagic, sizeof kMagic)) != 0)
      return reply(
          invalid("not-a-sweep-file",
                  "the body is not a SQLite database (a sweep.db made by octosim sweep run or merge)"));
    fs::path dir = options_.import_dir.empty() ? fs::temp_directory_path() : options_.import_dir;
    std::random_device rd;
    const fs::path file = dir / ("octosim-import-" + std::to_string(rd()) + std::to_string(rd()) + ".db");
    struct Remove {
      fs::path p;
      ~Remove() {
        std::error_code ec;
        fs::remove(p, ec);
        fs::remove(p.string() + "-wal", ec);
        fs::remove(p.string() + "-shm", ec);
      }
    } remove{file};
    try {
      {
        std::ofstream out(file, std::ios::binary);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (!out) throw std::runtime_error("cannot write " + file.string());
      }
      // The merge ATTACHes the file on a connection of its own (no transaction may be open on
      // it), beside the writer's: SQLite's busy timeout orders the two.
      store::Database out = store::Database::open(impl_->store.path(), options_.migrations_dir.empty()
                                                                           ? store::find_migrations_dir()
                                                                           : options_.migrations_dir);
      sweep::MergeOptions mo;
      mo.version = options_.version;
      mo.git_commit = options_.git_commit;
      mo.single_spec_output = false;
      sweep::MergeResult r = sweep::merge_sweeps(out, {file}, mo);
      ImportedSweep imported;
      imported.ids.push_back(r.sweep_id);
      imported.flights_added = r.flights_added;
      reply(std::move(imported));
    } catch (const sweep::SpecMismatch& e) {
      reply(invalid("mixed-specs", e.what()));
    } catch (const std::invalid_argument& e) {
      reply(invalid("not-a-sweep-file", e.what()));
    } catch (const store::StoreError& e) {
      reply(invalid("not-a-sweep-file",
                    std::string("the file cannot be read as a sweep database: ") + e.what()));
    } catch (const std::exception& e) {
      reply(internal(e));
    }
  });
}

void SweepService::after(std::chrono::milliseconds delay, std::function<void()> f) {
  {
    std::lock_guard lock(impl_->mu);
    if (impl_->stopping) return;  // the server has closed its connections: nobody waits for `f`
  }
  auto timer = std::make_shared<boost::asio::steady_timer>(impl_->pool.get_executor(), delay);
  timer->async_wait([timer, f = std::move(f)](const boost::system::error_code&) { f(); });
}

}  // namespace octosim::service
