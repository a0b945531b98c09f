// Worker threads claim scenes in order; the calling thread writes them strictly in scene order
// through a bounded reorder window, so output never depends on scheduling.
#include "datagen/generate.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "datagen/metadata.hpp"
#include "datagen/scene_generator.hpp"
#include "dataset/dataset.hpp"

namespace pushgn::datagen {
namespace {

using Clock = std::chrono::steady_clock;

// How many complete scenes (in shard order from `first`) an earlier partial file holds, and the
// byte offset where they end.
struct ResumePoint {
  std::uint64_t scenes = 0;
  std::uint64_t bytes = 0;
};

ResumePoint find_resume_point(const std::string& partial, const std::string& metadata, std::uint32_t version,
                              std::uint64_t first, int pushes) {
  data::Reader reader(partial, data::OpenMode::allow_unfinished);
  if (reader.format_version() != version) {
    throw Error(partial + ": an interrupted generation in dataset format version " +
                std::to_string(reader.format_version()) + ", these settings write version " + std::to_string(version) +
                "; delete it or rerun with the settings it was started with");
  }
  nlohmann::json found = nlohmann::json::parse(reader.metadata_json(), nullptr, false),
                 wanted = nlohmann::json::parse(metadata);
  drop_writer_version(found);  // a newer pushgn of the same generator revision goes on where an older one stopped
  drop_writer_version(wanted);
  if (found.is_discarded() || found != wanted) {  // discarded: not JSON, so not from pushgn datagen
    throw Error(partial +
                ": an interrupted generation with different settings (metadata differs); delete it or rerun "
                "with the settings it was started with");
  }
  ResumePoint point{0, reader.offset()};
  data::Sample s;
  std::uint32_t expected_index = 0;
  while (reader.next(s)) {
    if (s.info.scene != first + point.scenes || s.info.push_index != expected_index)
      break;  // not ours: regenerate from here
    if (++expected_index == static_cast<std::uint32_t>(pushes)) {
      ++point.scenes;
      point.bytes = reader.offset();
      expected_index = 0;
    }
  }
  return point;
}

}  // namespace

RunResult generate_dataset(const GeneratorConfig& config, const std::string& out, const RunOptions& options) {
  validate(config);
  if (options.shard.count < 1 || options.shard.index >= options.shard.count) throw Error("invalid shard");
  if (options.threads < 1) throw Error("thread count must be at least 1");
  if (std::filesystem::exists(out)) throw Error(out + ": already exists (delete it to generate again)");

  const std::string metadata = metadata_json(config, options.shard);
  const std::uint64_t first = options.shard.first_scene(config.scenes), end = options.shard.end_scene(config.scenes);
  const auto pushes = static_cast<std::uint64_t>(config.scene.pushes);

  RunResult result;
  result.partial_path = out + ".partial";
  std::unique_ptr<data::Writer> writer;
  // A partial file killed before its header and metadata were written holds nothing: start afresh.
  if (std::filesystem::exists(result.partial_path) && !data::ends_before_first_record(result.partial_path)) {
    const ResumePoint point =
        find_resume_point(result.partial_path, metadata, dataset_format_version(config), first, config.scene.pushes);
    writer = std::make_unique<data::Writer>(result.partial_path, point.bytes);
    result.scenes_resumed = point.scenes;
  } else {
    writer = std::make_unique<data::Writer>(result.partial_path, metadata, dataset_format_version(config));
  }

  const std::uint64_t todo_first = first + result.scenes_resumed;
  const std::uint64_t todo = end - todo_first;
  const auto window = static_cast<std::uint64_t>(2 * options.threads);  // scenes held out of order, at most

  std::mutex mutex;
  std::condition_variable ready;                            // a scene finished (or a worker failed)
  std::condition_variable room;                             // the writer made room in the window
  std::map<std::uint64_t, std::vector<data::Sample>> done;  // by position in todo
  std::uint64_t next_claim = 0, next_write = 0;
  std::atomic<bool> abort{false};
  std::exception_ptr failure;
  std::uint64_t redrawn = 0;

  auto should_stop = [&] { return abort.load() || (options.stop && options.stop()); };
  auto worker = [&] {
    try {
      for (;;) {
        std::uint64_t job;
        {
          std::unique_lock lock(mutex);
          room.wait(lock, [&] { return should_stop() || next_claim >= todo || next_claim < next_write + window; });
          if (should_stop() || next_claim >= todo) return;
          job = next_claim++;
        }
        SceneResult scene = generate_scene(config, todo_first + job, should_stop);
        if (scene.samples.empty()) return;  // stopped mid-scene: the scene is dropped and redone on resume
        std::lock_guard lock(mutex);
        if (scene.attempt > 0) ++redrawn;
        done.emplace(job, std::move(scene.samples));
        ready.notify_all();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      abort = true;
      ready.notify_all();
      room.notify_all();
    }
  };

  const auto started = Clock::now();
  auto report = [&] {
    if (!options.on_progress) return;
    Progress p;
    p.pushes_new = next_write * pushes;
    p.pushes_done = (result.scenes_resumed + next_write) * pushes;
    p.pushes_total = (end - first) * pushes;
    p.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    options.on_progress(p);
  };

  std::vector<std::thread> threads;
  // Joins the workers on every exit path, exceptions included.
  struct JoinGuard {
    std::vector<std::thread>& threads;
    std::atomic<bool>& abort;
    std::condition_variable& room;
    std::mutex& mutex;
    ~JoinGuard() {
      {
        std::lock_guard lock(mutex);
        abort = true;
      }
      room.notify_all();
      for (auto& t : threads) t.join();
    }
  };
  {
    JoinGuard guard{threads, abort, room, mutex};
    for (int t = 0; t < options.threads; ++t) threads.emplace_back(worker);
    auto last_report = Clock::now();
    const auto interval =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_interval));
    // A stop request (a signal handler setting a flag) cannot notify `ready`, so the wait is sliced:
    // the run stops within a slice of the request, not within a progress interval (which a log may
    // set to minutes), and an interval of 0 does not spin.
    const auto slice = std::chrono::milliseconds(50);
    while (next_write < todo) {
      std::vector<data::Sample> scene;
      {
        std::unique_lock lock(mutex);
        ready.wait_for(lock, slice, [&] { return done.count(next_write) > 0 || should_stop(); });
        if (done.count(next_write)) {
          scene = std::move(done[next_write]);
          done.erase(next_write);
        } else if (should_stop()) {
          break;
        }
      }
      if (!scene.empty()) {
        for (const auto& s : scene) writer->write(s);
        std::lock_guard lock(mutex);
        ++next_write;
        room.notify_all();
      }
      if (Clock::now() - last_report >= interval) {
        report();
        last_report = Clock::now();
      }
    }
  }
  // Scenes that finished while stopping still extend the partial file, as far as they are in order.
  while (done.count(next_write)) {
    for (const auto& s : done[next_write]) writer->write(s);
    done.erase(next_write++);
  }
  writer->close();
  report();

  result.pushes_new = next_write * pushes;
  result.scenes_written = result.scenes_resumed + next_write;
  result.pushes_written = result.scenes_written * pushes;
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  result.scenes_redrawn = redrawn;
  if (failure) std::rethrow_exception(failure);
  result.complete = next_write == todo;
  if (result.complete) std::filesystem::rename(result.partial_path, out);
  return result;
}

}  // namespace pushgn::datagen
