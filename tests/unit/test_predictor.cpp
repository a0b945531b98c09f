// World-frame prediction: symmetries the model must respect whatever its weights.
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <thread>

#include "unit/test_support.hpp"

namespace pushgn {
namespace {

Predictor random_predictor() { return Predictor(Model(ModelParams::random(Architecture::paper(), 21))); }

TEST(Predictor, PermutationEquivariance) {
  std::mt19937_64 rng(10);
  Predictor pred = random_predictor();
  const Scene s = test::random_scene(5, rng);
  const Push push = test::random_push(s, rng);
  const int perm[] = {3, 0, 4, 1, 2};
  Scene shuffled;
  for (int i : perm) shuffled.objects.push_back(s.objects[i]);
  std::vector<Scene> a, b;
  pred.predict(s, std::span(&push, 1), a);
  pred.predict(shuffled, std::span(&push, 1), b);
  for (int k = 0; k < 5; ++k) {
    const Object& x = a[0].objects[perm[k]];
    const Object& y = b[0].objects[k];
    EXPECT_EQ(x.name, y.name);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(x.position[i], y.position[i], 1e-5);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(x.rotation[i], y.rotation[i], 1e-5);
  }
}

TEST(Predictor, InvariantUnderRigidMotionOfSceneAndPush) {
  std::mt19937_64 rng(11);
  Predictor pred = random_predictor();
  const Scene s = test::random_scene(4, rng);
  const Push push = test::random_push(s, rng);
  // Rotate everything by yaw 1.1 rad about z and shift horizontally.
  const Frame motion{test::rotation_ypr(1.1, 0, 0), {0.3, -0.7, 0}};
  Scene moved;
  for (const Object& o : s.objects) moved.objects.push_back(from_frame(motion, o));
  const Object d =
      from_frame({motion.rotation, {0, 0, 0}}, Object{"", push.direction, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, 1, 1}});
  const Object e = from_frame(motion, Object{"", push.endpoint, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, 1, 1}});
  const Push moved_push{d.position, e.position};

  std::vector<Scene> a, b;
  pred.predict(s, std::span(&push, 1), a);
  pred.predict(moved, std::span(&moved_push, 1), b);
  for (int k = 0; k < 4; ++k) {
    const Object expect = from_frame(motion, a[0].objects[k]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(b[0].objects[k].position[i], expect.position[i], 1e-5);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(b[0].objects[k].rotation[i], expect.rotation[i], 1e-5);
  }
}

TEST(Predictor, SingleObjectAndProperRotations) {
  std::mt19937_64 rng(12);
  Predictor pred = random_predictor();
  const Scene s = test::random_scene(1, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 20; ++i) pushes.push_back(test::random_push(s, rng));
  std::vector<Scene> out;
  pred.predict(s, pushes, out);
  ASSERT_EQ(out.size(), 20u);
  for (const Scene& o : out) {
    ASSERT_EQ(o.objects.size(), 1u);
    EXPECT_LT(orthonormality_error(o.objects[0].rotation), 1e-9);
    EXPECT_NEAR(determinant(o.objects[0].rotation), 1.0, 1e-9);
    EXPECT_EQ(o.objects[0].size, s.objects[0].size);
  }
}

TEST(Predictor, ManyScenesMatchOneAtATime) {
  std::mt19937_64 rng(13);
  Predictor pred = random_predictor();
  std::vector<Scene> scenes;
  std::vector<Push> pushes;
  for (int n : {2, 5, 1, 3}) {
    scenes.push_back(test::random_scene(n, rng));
    pushes.push_back(test::random_push(scenes.back(), rng));
  }
  std::vector<Scene> together, alone;
  pred.predict(scenes, pushes, together);
  for (std::size_t g = 0; g < scenes.size(); ++g) {
    pred.predict(scenes[g], std::span(&pushes[g], 1), alone);
    for (std::size_t k = 0; k < scenes[g].objects.size(); ++k) {
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(together[g].objects[k].position[i], alone[0].objects[k].position[i], 1e-5);
    }
  }
  EXPECT_THROW(pred.predict(std::span(scenes).first(2), pushes, together), Error);
}

// Mirror averaging: the mean of the push's outcome and its mirror image's outcome mirrored back,
// computed here from two plain predictions; the result is mirror-equivariant (the mirrored scene
// gets the mirror image of the prediction); batch limits count both copies.
TEST(Predictor, MirrorAverage) {
  std::mt19937_64 rng(14);
  const Model model(ModelParams::random(Architecture::paper(), 22));
  PredictorOptions options;
  Predictor plain(model, options);
  options.mirror_average = true;
  Predictor averaged(model, options);
  std::vector<Scene> scenes;
  std::vector<Push> pushes;
  for (int n : {4, 1, 3}) {
    scenes.push_back(test::random_scene(n, rng));
    pushes.push_back(test::random_push(scenes.back(), rng));
  }
  std::vector<Scene> got, a, b, mirrored_got;
  averaged.predict(scenes, pushes, got);
  ASSERT_EQ(got.size(), scenes.size());
  double largest_change = 0;
  for (std::size_t g = 0; g < scenes.size(); ++g) {
    const Scene mirrored = test::mirrored_scene(scenes[g], pushes[g]);
    plain.predict(scenes[g], std::span(&pushes[g], 1), a);
    plain.predict(mirrored, std::span(&pushes[g], 1), b);
    const Scene back = test::mirrored_scene(b[0], pushes[g]);
    averaged.predict(mirrored, std::span(&pushes[g], 1), mirrored_got);
    const Scene equivariant = test::mirrored_scene(mirrored_got[0], pushes[g]);
    for (std::size_t k = 0; k < scenes[g].objects.size(); ++k) {
      const Object& o = got[g].objects[k];
      EXPECT_EQ(o.name, scenes[g].objects[k].name);
      EXPECT_EQ(o.size, scenes[g].objects[k].size);
      // The mean of the two rotations, the second turned by whichever of the cuboid's half-turn
      // symmetries (columns negated in pairs) brings it closest to the first.
      const Mat3 &ra = a[0].objects[k].rotation, &rb = back.objects[k].rotation;
      Mat3 want{};
      double closest = -10;
      for (const std::array<double, 3> sign : {std::array<double, 3>{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}) {
        Mat3 turned = rb, mean;
        for (int i = 0; i < 9; ++i) turned[i] *= sign[i % 3];
        double trace = 0;
        for (int i = 0; i < 9; ++i) trace += ra[i] * turned[i];
        for (int i = 0; i < 9; ++i) mean[i] = 0.5 * (ra[i] + turned[i]);
        if (trace > closest) closest = trace, want = nearest_rotation(mean);
      }
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(o.position[i], 0.5 * (a[0].objects[k].position[i] + back.objects[k].position[i]), 1e-5);
        EXPECT_NEAR(o.position[i], equivariant.objects[k].position[i], 1e-5);
        largest_change = std::max(largest_change, std::abs(o.position[i] - a[0].objects[k].position[i]));
      }
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(o.rotation[i], want[i], 1e-5);
      // Equivariant up to the box's own half-turn symmetries (which copy the mean is labelled by).
      double off = 10;
      for (const std::array<double, 3> sign : {std::array<double, 3>{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}) {
        double largest = 0;
        for (int i = 0; i < 9; ++i)
          largest = std::max(largest, std::abs(o.rotation[i] - sign[i % 3] * equivariant.objects[k].rotation[i]));
        off = std::min(off, largest);
      }
      EXPECT_LT(off, 1e-5);
      EXPECT_NEAR(determinant(o.rotation), 1.0, 1e-9);
    }
  }
  EXPECT_GT(largest_change, 1e-3) << "a random model is not mirror-symmetric: averaging must change something";

  // One push's two copies must fit the memory limit that one copy alone fits.
  const Scene& big = scenes[0];
  options.max_batch_bytes = batch_bytes(big.objects.size(), big.objects.size() * (big.objects.size() - 1));
  Predictor tight(model, options);
  EXPECT_THROW(tight.predict(big, std::span(&pushes[0], 1), got), Error);
  options.mirror_average = false;
  Predictor tight_plain(model, options);
  EXPECT_NO_THROW(tight_plain.predict(big, std::span(&pushes[0], 1), got));
}

// Pusher inputs (docs/model.md): a model that reads the pusher predicts differently for another
// one, per push when asked; a model that does not is unaffected; a bad size is refused.
TEST(Predictor, PusherInputs) {
  std::mt19937_64 rng(14);
  Architecture a = Architecture::paper();
  a.set_pusher_inputs(true);
  ModelParams params = ModelParams::random(a, 22);
  params.node_in.mean[15] = 0.08f;
  params.node_in.std[15] = 0.012f;
  params.node_in.mean[16] = 0.035f;
  params.node_in.std[16] = 0.009f;
  Predictor pred{Model(params)};
  EXPECT_EQ(pred.options().pusher.width, 0.08);
  EXPECT_EQ(pred.options().pusher.depth, 0.03);
  std::vector<Scene> scenes;
  std::vector<Push> pushes;
  for (int n : {3, 1, 4}) {
    scenes.push_back(test::random_scene(n, rng));
    pushes.push_back(test::random_push(scenes.back(), rng));
  }
  const std::vector<Pusher> pushers = {{0.06, 0.02}, {0.10, 0.05}, {0.08, 0.03}};
  std::vector<Scene> each, one, defaults;
  pred.predict(scenes, pushes, pushers, each);
  pred.predict(scenes, pushes, defaults);
  for (std::size_t g = 0; g < scenes.size(); ++g) {
    pred.set_pusher(pushers[g]);
    pred.predict(scenes[g], std::span(&pushes[g], 1), one);
    EXPECT_EQ(one[0].objects[0].position, each[g].objects[0].position) << g;
    // Only the default pusher (the third) predicts the default's outcome.
    EXPECT_EQ(defaults[g].objects[0].position == each[g].objects[0].position, g == 2) << g;
  }
  EXPECT_THROW(pred.predict(scenes, pushes, std::span(pushers).first(2), each), Error);
  EXPECT_THROW(pred.set_pusher({NAN, 0.03}), Error);
  EXPECT_THROW(pred.set_pusher({0.08, 0}), Error);
  EXPECT_THROW(pred.set_pusher({1.5, 0.03}), Error);
  EXPECT_THROW(pred.predict(scenes, pushes, std::vector<Pusher>{{0.08, 0.03}, {-1, 0.03}, {0.08, 0.03}}, each), Error);
  PredictorOptions bad;
  bad.pusher.depth = INFINITY;
  EXPECT_THROW(Predictor(Model(params), bad), Error);

  // The paper model has no pusher inputs: every pusher gives the same bytes.
  Predictor blind = random_predictor();
  std::vector<Scene> x, y;
  blind.predict(scenes, pushes, x);
  blind.predict(scenes, pushes, pushers, y);
  for (std::size_t g = 0; g < scenes.size(); ++g) {
    for (std::size_t k = 0; k < scenes[g].objects.size(); ++k) {
      EXPECT_EQ(x[g].objects[k].position, y[g].objects[k].position);
      EXPECT_EQ(x[g].objects[k].rotation, y[g].objects[k].rotation);
    }
  }
}

// One Model, many predictors: made concurrently from four threads, each predicts the same bytes
// as a predictor made alone (the shared packing is complete before anyone uses it).
TEST(Predictor, PredictorsSharingAModelAgreeAcrossThreads) {
  std::mt19937_64 rng(17);
  const Model model(ModelParams::random(Architecture::paper(), 23));
  const Scene scene = test::random_scene(4, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 6; ++i) pushes.push_back(test::random_push(scene, rng));
  PredictorOptions one_thread;
  one_thread.threads = 1;
  std::vector<Scene> want;
  Predictor(Model(ModelParams::random(Architecture::paper(), 23)), one_thread).predict(scene, pushes, want);
  std::vector<std::vector<Scene>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Predictor p(model, one_thread);
      for (int r = 0; r < 3; ++r) p.predict(scene, pushes, got[static_cast<std::size_t>(t)]);
    });
  }
  for (std::thread& th : threads) th.join();
  for (const std::vector<Scene>& g : got) {
    ASSERT_EQ(g.size(), want.size());
    for (std::size_t p = 0; p < want.size(); ++p) {
      for (std::size_t k = 0; k < want[p].objects.size(); ++k) {
        EXPECT_EQ(0, std::memcmp(g[p].objects[k].position.data(), want[p].objects[k].position.data(), sizeof(Vec3)));
      }
    }
  }
}

namespace {

// Positions of every object of every predicted scene, for byte comparisons.
std::vector<Vec3> positions(const std::vector<Scene>& scenes) {
  std::vector<Vec3> p;
  for (const Scene& s : scenes)
    for (const Object& o : s.objects) p.push_back(o.position);
  return p;
}

bool same_bytes(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// Threads now alive in this process (Linux).
int process_threads() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

// A caller's pool as a program might have one: runs the tasks on fresh threads and counts calls.
struct CountingPool {
  std::atomic<int> calls{0}, most_tasks{0};
  static void parallel_for(void* pool, int count, void (*task)(void*, int), void* context) {
    CountingPool& self = *static_cast<CountingPool*>(pool);
    self.calls.fetch_add(1);
    int seen = self.most_tasks.load();
    while (count > seen && !self.most_tasks.compare_exchange_weak(seen, count)) {
    }
    std::vector<std::thread> threads;
    for (int i = 0; i < count; ++i) threads.emplace_back([=] { task(context, i); });
    for (std::thread& t : threads) t.join();
  }
};

}  // namespace

// Predictors with the default threads share one process-wide pool: eight of them on one model
// start no threads beyond the first one's pool; used at once from four threads (a busy pool
// runs a call on its caller) each gives the bytes of a one-thread predictor.
TEST(Predictor, PredictorsShareOneProcessPool) {
  std::mt19937_64 rng(19);
  const Model model(ModelParams::random(Architecture::paper(), 23));
  const Scene scene = test::random_scene(6, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 300; ++i) pushes.push_back(test::random_push(scene, rng));
  PredictorOptions one_thread, three_threads;
  one_thread.threads = 1;
  three_threads.threads = 3;  // more than CI's cores: the pool has them all the same
  std::vector<Scene> out;
  Predictor(model, one_thread).predict(scene, pushes, out);
  const std::vector<Vec3> want = positions(out);

  std::vector<Predictor> predictors;
  predictors.emplace_back(model, three_threads);
  const int threads_with_one = process_threads();
  for (int i = 1; i < 8; ++i) predictors.emplace_back(model, three_threads);
  EXPECT_EQ(process_threads(), threads_with_one);
  EXPECT_EQ(predictors.back().options().threads, 3);

  std::vector<std::vector<Vec3>> got(4);
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t) {
    callers.emplace_back([&, t] {
      std::vector<Scene> o;
      for (int r = 0; r < 3; ++r) {
        predictors[static_cast<std::size_t>(t)].predict(scene, pushes, o);
        if (r == 0)
          got[static_cast<std::size_t>(t)] = positions(o);
        else if (!same_bytes(positions(o), got[static_cast<std::size_t>(t)]))
          got[static_cast<std::size_t>(t)].clear();
      }
    });
  }
  for (std::thread& c : callers) c.join();
  for (const std::vector<Vec3>& g : got) EXPECT_TRUE(same_bytes(g, want));
}

// A caller's pool: pushgn splits a call into at most `concurrency` tasks on it, starts no
// threads, and gives the same bytes as one thread; a bad concurrency is an error.
TEST(Predictor, RunsOnTheCallersPool) {
  std::mt19937_64 rng(21);
  const Model model(ModelParams::random(Architecture::paper(), 23));
  const Scene scene = test::random_scene(5, rng);
  std::vector<Push> pushes;
  for (int i = 0; i < 400; ++i) pushes.push_back(test::random_push(scene, rng));
  PredictorOptions one_thread;
  one_thread.threads = 1;
  std::vector<Scene> out;
  Predictor(model, one_thread).predict(scene, pushes, out);
  const std::vector<Vec3> want = positions(out);

  CountingPool pool;
  PredictorOptions options;
  options.caller_pool = {&CountingPool::parallel_for, &pool, 3};
  Predictor predictor(model, options);
  EXPECT_EQ(predictor.options().threads, 3);
  predictor.predict(scene, pushes, out);
  EXPECT_TRUE(same_bytes(positions(out), want));
  EXPECT_EQ(pool.calls.load(), 1);
  EXPECT_EQ(pool.most_tasks.load(), 3);

  options.caller_pool.concurrency = 0;
  try {
    Predictor bad(model, options);
    ADD_FAILURE() << "concurrency 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("caller_pool.concurrency is 0"), std::string::npos) << e.what();
  }
}

#if !defined(__SANITIZE_ADDRESS__)
// The packed weights live with the model: a second predictor of the same model (same ISA and
// precision) costs its workspace only, far less heap than the first, which packed them.
TEST(Predictor, FurtherPredictorsDoNotRepackTheWeights) {
  const Model model(ModelParams::random(Architecture::paper(), 29));
  PredictorOptions options;
  options.threads = 1;
  auto heap = [] {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<long long>(m.uordblks + m.hblkhd);  // small blocks and mmapped ones
  };
  const long long start = heap();
  Predictor first(model, options);
  const long long after_first = heap();
  Predictor second(model, options);
  const long long after_second = heap();
  const long long first_bytes = after_first - start, second_bytes = after_second - after_first;
  std::printf("heap: first predictor %lld bytes, second %lld bytes\n", first_bytes, second_bytes);
  {
    // For the record (docs/performance.md): each one's workspace after 200 pushes on 5 boxes.
    std::mt19937_64 rng(31);
    const Scene scene = test::random_scene(5, rng);
    std::vector<Push> pushes;
    for (int i = 0; i < 200; ++i) pushes.push_back(test::random_push(scene, rng));
    std::vector<Scene> out;
    const long long before = heap();
    first.predict(scene, pushes, out);
    const long long mid = heap();
    second.predict(scene, pushes, out);
    std::printf("heap: workspace for 200 pushes of 5 boxes: first %lld bytes, second %lld bytes\n", mid - before,
                heap() - mid);
  }
  EXPECT_GT(first_bytes, 4 * 255826);  // at least the fp32 weights, packed
  EXPECT_LT(second_bytes, first_bytes / 4);
}
#endif

// Calls whose graphs would not fit are refused at once with the counts and the limit, before
// any graph is built: huge push counts, huge scenes, a small limit; a call within it still runs.
TEST(Predictor, RefusesBatchesOverTheMemoryLimit) {
  std::mt19937_64 rng(41);
  PredictorOptions wide;
  wide.max_objects = kMaxObjects;
  Predictor pred(Model(ModelParams::random(Architecture::paper(), 21)), wide);
  std::vector<Scene> out;
  const Scene big = test::random_scene(256, rng);
  const std::vector<Push> many(100000, test::random_push(big, rng));
  try {
    pred.predict(big, many, out);
    FAIL() << "100,000 pushes of 256 objects were accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("100000 pushes"), std::string::npos) << m;
    EXPECT_NE(m.find("6528000000 edges"), std::string::npos) << m;
    EXPECT_NE(m.find("max_batch_bytes"), std::string::npos) << m;
  }
  const Scene ten = test::random_scene(10, rng);
  const std::vector<Push> million(1000000, test::random_push(ten, rng));
  EXPECT_THROW(pred.predict(ten, million, out), Error);
  // Scenes of 3,000 and 1,000,000 objects, with the default options and the widest: the object
  // limit names the count, itself and the memory one push would take.
  Predictor standard = random_predictor();
  for (int n : {3000, 1000000}) {
    const Scene huge = test::random_scene(n, rng);
    for (Predictor* p : {&standard, &pred}) {
      try {
        p->predict(huge, std::vector<Push>(1, test::random_push(huge, rng)), out);
        ADD_FAILURE() << "a scene of " << n << " objects was accepted";
      } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("has " + std::to_string(n) + " objects"), std::string::npos) << m;
        EXPECT_NE(m.find(p == &standard ? "limit of 64" : "limit of 256"), std::string::npos) << m;
        EXPECT_NE(m.find("max_objects"), std::string::npos) << m;
        EXPECT_NE(m.find("MiB per push"), std::string::npos) << m;
      }
    }
  }
  // 65 objects: over the default, within a raised limit; limits outside [1, 256] are refused.
  const Scene sixty_five = test::random_scene(65, rng);
  const std::vector<Push> one(1, test::random_push(sixty_five, rng));
  EXPECT_THROW(standard.predict(sixty_five, one, out), Error);
  PredictorOptions raised;
  raised.max_objects = 65;
  Predictor roomy(Model(ModelParams::random(Architecture::paper(), 21)), raised);
  EXPECT_NO_THROW(roomy.predict(sixty_five, one, out));
  for (int bad : {0, kMaxObjects + 1}) {
    PredictorOptions o;
    o.max_objects = bad;
    EXPECT_THROW(Predictor(Model(ModelParams::random(Architecture::paper(), 21)), o), Error) << bad;
  }
  // A small limit: 5 objects (20 edges) need batch_bytes(5, 20) per push.
  PredictorOptions small;
  small.max_batch_bytes = 3 * batch_bytes(5, 20);
  Predictor tight(Model(ModelParams::random(Architecture::paper(), 21)), small);
  const Scene five = test::random_scene(5, rng);
  const std::vector<Push> three(3, test::random_push(five, rng)), four(4, test::random_push(five, rng));
  EXPECT_NO_THROW(tight.predict(five, three, out));
  EXPECT_THROW(tight.predict(five, four, out), Error);
  std::vector<Scene> scenes(4, five);
  EXPECT_THROW(tight.predict(scenes, four, out), Error);
  PredictorOptions zero;
  zero.max_batch_bytes = 0;
  EXPECT_THROW(Predictor(Model(ModelParams::random(Architecture::paper(), 21)), zero), Error);
}

TEST(Predictor, RejectsBadScenes) {
  Predictor pred = random_predictor();
  const Push push{{1, 0, 0}, {0, 0, 0.065}};
  std::vector<Scene> out;
  EXPECT_THROW(pred.predict(Scene{}, std::span(&push, 1), out), Error);
  Scene s;
  s.objects.push_back(Object{"a", {0, 0, 0.05}, {1, 0, 0, 0, 2, 0, 0, 0, 1}, {0.1, 0.1, 0.1}});
  EXPECT_THROW(pred.predict(s, std::span(&push, 1), out), Error);
}

}  // namespace
}  // namespace pushgn
