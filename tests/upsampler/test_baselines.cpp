// The comparison networks (PU-Net, 3PU, PU-GAN, PointNetFCAE): shapes, parameter counts against the layer
// lists written out by hand, a few optimiser steps that lower each published objective on a tiny batch,
// checkpoint round trips through load_model, the shared input and base of model_input.hpp (every model
// given the interp base starts exactly at the interp baseline), and the ball query against brute force.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/model_input.hpp"
#include "pcdist/upsampler/grouping.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/objective.hpp"
#include "pcdist/upsampler/pugan.hpp"
#include "pcdist/upsampler/self_attention.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::ScratchDir;

UpsamplerConfig smoke(const std::string& model) {
  auto c = config_by_name("smoke");
  c.model = model;
  return c;
}

/// smoke(model) with the interp base and the sensor features: the input every model can be given.
UpsamplerConfig smoke_with_base(const std::string& model) {
  auto c = smoke(model);
  c.base = "interp";
  c.sensor_features = true;
  return c;
}

/// A B x n x input_channels(c) input: points in [-1, 1]^3, partners a random step away, unit sensor directions.
torch::Tensor random_input(const UpsamplerConfig& c, std::int64_t batch, std::int64_t n) {
  const auto xyz = torch::rand({batch, n, 3}) * 2 - 1;
  std::vector<torch::Tensor> parts{xyz};
  if (c.base == "interp") parts.push_back(xyz + 0.1 * (torch::rand({batch, n, 3}) - 0.5));
  if (c.sensor_features) {
    const auto d = torch::randn({batch, n, 3});
    parts.push_back(d / d.norm(2, 2, true));
    parts.push_back(torch::rand({batch, n, 1}) * 3);
  }
  return torch::cat(parts, 2);
}

const std::vector<std::string> kComparisonModels{"points", "punet", "3pu", "pugan"};

/// A dense layer (1x1 convolution or linear) in -> out: weights and bias.
std::int64_t dense(std::int64_t in, std::int64_t out) { return in * out + out; }
/// self_attention.hpp's unit on c channels: query and key to c / 4, value to c, gamma.
std::int64_t attention(std::int64_t c) { return 2 * dense(c, c / 4) + dense(c, c) + 1; }
/// dense_features.hpp with its defaults: first 24, 2 blocks of compress 24 and 3 layers of growth 12.
std::int64_t dense_features() {
  const std::int64_t layers = dense(48, 12) + dense(60, 12) + dense(72, 12);
  return dense(3, 24) + dense(24, 24) + layers + dense(60, 24) + layers;
}

TEST(Baselines, ShapesOfEveryModel) {
  torch::manual_seed(0);
  for (const std::string m : {"points", "punet", "3pu", "pugan", "fcae"}) {
    const auto c = smoke(m);
    const auto net = make_model(c);
    const auto n = c.patch_points;
    const auto input = torch::rand({2, m == "fcae" ? 2 * n : n, 3}) * 2 - 1;
    const auto out = net->forward(input);
    EXPECT_EQ(out.sizes(), (std::vector<std::int64_t>{2, 2 * n, 3})) << m;
    EXPECT_TRUE(torch::isfinite(out).all().item<bool>()) << m;
  }
  EXPECT_THROW(make_model(smoke("pointnet++")), std::invalid_argument);
  for (const auto& m : kComparisonModels) {
    const auto c = smoke_with_base(m);
    const auto out = make_model(c)->forward(random_input(c, 2, c.patch_points));
    EXPECT_EQ(out.sizes(), (std::vector<std::int64_t>{2, 2 * c.patch_points, 3})) << m;
    EXPECT_TRUE(torch::isfinite(out).all().item<bool>()) << m;
  }
  EXPECT_THROW(make_model(smoke("punet"))->forward(torch::rand({1, 64, 6})), std::invalid_argument);
  EXPECT_THROW(make_model(smoke_with_base("pugan"))->forward(torch::rand({1, 64, 3})), std::invalid_argument);
  EXPECT_THROW(make_model(smoke("fcae"))->forward(torch::rand({1, 64, 3})), std::invalid_argument);  // needs 2n points
}

// make_model builds exactly the configurations check_config accepts (and config_from_json reads back).
TEST(Baselines, MakeModelRefusesWhatCheckConfigRefuses) {
  std::vector<UpsamplerConfig> bad;
  bad.push_back(smoke("pointnet++"));
  auto interp = smoke("fcae");  // the autoencoder reconstructs xyz patches: no base, no extra channels
  interp.base = "interp";
  bad.push_back(interp);
  auto sensor = smoke("fcae");
  sensor.sensor_features = true;
  bad.push_back(sensor);
  auto base = smoke("points");
  base.base = "mean";
  bad.push_back(base);
  auto schedule = smoke("points");
  schedule.lr_schedule = "step";
  bad.push_back(schedule);
  auto fraction = smoke("points");
  fraction.lr_final_fraction = 0.0;
  bad.push_back(fraction);
  for (const auto& c : bad) {
    EXPECT_THROW(check_config(c), std::invalid_argument) << to_json(c).dump();
    EXPECT_THROW(make_model(c), std::invalid_argument) << to_json(c).dump();
    EXPECT_THROW(config_from_json(to_json(c)), std::invalid_argument) << to_json(c).dump();
  }
  auto points = smoke("points");
  points.base = "interp";
  points.sensor_features = true;
  for (const auto& c : {points, smoke("punet"), smoke("fcae"), smoke_with_base("punet"), smoke_with_base("3pu"), smoke_with_base("pugan")}) {
    EXPECT_NO_THROW(check_config(c)) << to_json(c).dump();
    EXPECT_NO_THROW((void)make_model(c)) << to_json(c).dump();
  }
}

TEST(Baselines, ParameterCountsMatchTheLayerLists) {
  const std::int64_t punet = (dense(3, 16) + dense(16, 16) + dense(16, 32)) + (dense(35, 32) + dense(32, 32) + dense(32, 64)) +
                             (dense(67, 64) + dense(64, 64) + dense(64, 128)) +
                             (dense(131, 128) + dense(128, 128) + dense(128, 256)) +
                             (dense(64, 32) + dense(128, 32) + dense(256, 32)) + 2 * (dense(131, 64) + dense(64, 32)) +
                             dense(32, 32) + dense(32, 3);
  EXPECT_EQ(parameter_count(*make_model(smoke("punet"))), punet);
  const std::int64_t pu3 = dense_features() + dense(145, 64) + dense(64, 32) + dense(32, 3);
  EXPECT_EQ(parameter_count(*make_model(smoke("3pu"))), pu3);
  const std::int64_t up = attention(66) + dense(66, 64) + dense(64, 64);
  const std::int64_t generator = dense_features() + dense(144, 64) + 2 * up + dense(128, 64) + dense(64, 64) + dense(64, 32) + dense(32, 3);
  const std::int64_t critic = dense(3, 32) + dense(32, 64) + dense(128, 64) + attention(64) + dense(64, 128) + dense(128, 64) + dense(64, 1);
  const auto gan = make_model(smoke("pugan"));
  EXPECT_EQ(parameter_count(*gan), generator + critic);
  ASSERT_NE(gan->discriminator(), nullptr);
  EXPECT_EQ(parameter_count(*gan->discriminator()), critic);
  std::int64_t g = 0;
  for (const auto& p : gan->generator_parameters()) g += p.numel();
  EXPECT_EQ(g, generator);
  // the interp base and the sensor features add E = 7 input channels to the first layer only
  EXPECT_EQ(parameter_count(*make_model(smoke_with_base("punet"))), punet + 7 * 16);
  EXPECT_EQ(parameter_count(*make_model(smoke_with_base("3pu"))), pu3 + 7 * 24);
  EXPECT_EQ(parameter_count(*make_model(smoke_with_base("pugan"))), generator + critic + 7 * 24);
  const auto n = smoke("fcae").patch_points;
  EXPECT_EQ(parameter_count(*make_model(smoke("fcae"))),
            dense(3, 64) + dense(64, 128) + dense(128, 128) + dense(128, 256) + dense(256, 256) + dense(256, 6 * n));
}

TEST(Baselines, OptimiserStepsLowerEachPublishedObjective) {
  for (const std::string name : {"punet", "3pu", "pugan", "fcae", "punet+base", "3pu+base", "pugan+base"}) {
    torch::manual_seed(3);
    const bool with_base = name.ends_with("+base");
    const std::string m = with_base ? name.substr(0, name.size() - 5) : name;
    const auto c = with_base ? smoke_with_base(m) : smoke(m);
    const auto net = make_model(c);
    const auto n = c.patch_points;
    const auto target = torch::rand({2, 2 * n, 3}) - 0.5;
    auto input = m == "fcae" ? target : target.narrow(1, 0, n);
    if (with_base) {  // xyz: the kept points; partners and sensor channels as any input
      input = random_input(c, 2, n);
      input.narrow(2, 0, 3).copy_(target.narrow(1, 0, n));
    }
    LossOptions loss = training_loss(m == "fcae" ? "cd" : (published_loss(m) == "emd" ? "emd" : "cd"), c);
    torch::optim::Adam adam(net->generator_parameters(), torch::optim::AdamOptions(3e-3));
    double first = 0, last = 0;
    for (int step = 0; step < 8; ++step) {
      adam.zero_grad();
      const auto o = generator_objective(*net, net->forward(input), target, loss);
      o.total.backward();
      adam.step();
      (step == 0 ? first : last) = o.total.item<double>();
      EXPECT_TRUE(std::isfinite(o.total.item<double>())) << m;
    }
    EXPECT_LT(last, first) << m;
  }
}

// model_input.hpp's base rule, written out: with base interp, output row 2i is input point i and row 2i + 1
// is its partner plus the model's offset, which starts at 0; training moves the new rows only.
TEST(Baselines, InterpBaseStartsEveryModelAtTheInterpBaseline) {
  for (const auto& m : kComparisonModels) {
    torch::manual_seed(7);
    const auto c = smoke_with_base(m);
    const auto net = make_model(c);
    const auto n = c.patch_points;
    const auto input = random_input(c, 2, n);
    const auto xyz = input.narrow(2, 0, 3), partner = input.narrow(2, 3, 3);
    const auto out = net->forward(input).view({2, n, 2, 3});
    EXPECT_TRUE(torch::equal(out.select(2, 0), xyz)) << m;
    EXPECT_TRUE(torch::equal(out.select(2, 1), partner)) << m;
    const auto target = torch::rand({2, 2 * n, 3}) * 2 - 1;
    torch::optim::Adam adam(net->generator_parameters(), torch::optim::AdamOptions(1e-2));
    for (int step = 0; step < 2; ++step) {
      adam.zero_grad();
      generator_objective(*net, net->forward(input), target, training_loss("cd", c)).total.backward();
      adam.step();
    }
    const auto trained = net->forward(input).view({2, n, 2, 3});
    EXPECT_TRUE(torch::equal(trained.select(2, 0), xyz)) << m;
    EXPECT_GT((trained.select(2, 1) - partner).abs().max().item<double>(), 1e-6) << m;
  }
}

// The extra channels reach the output: changing only the sensor channels of the input moves a model's points.
TEST(Baselines, SensorChannelsReachEveryModel) {
  for (const auto& m : kComparisonModels) {
    torch::manual_seed(8);
    auto c = smoke(m);
    c.sensor_features = true;
    if (m == "points") c.residual = true;
    const auto net = make_model(c);
    const auto input = random_input(c, 1, c.patch_points);
    auto other = input.clone();
    other.narrow(2, 3, 4).copy_(random_input(c, 1, c.patch_points).narrow(2, 3, 4));
    EXPECT_TRUE(torch::equal(other.narrow(2, 0, 3), input.narrow(2, 0, 3))) << m;
    EXPECT_GT((net->forward(input) - net->forward(other)).abs().max().item<double>(), 1e-6) << m;
  }
}

// self_attention.hpp's formula written out in double: A_ij = softmax_j(sum_c q_ci k_cj), y_ci = gamma sum_j v_cj A_ij + x_ci.
TEST(Baselines, SelfAttentionIsItsFormula) {
  torch::manual_seed(9);
  SelfAttention unit(8);
  {
    torch::NoGradGuard no_grad;
    unit->gamma.fill_(0.7);
  }
  const auto x = torch::randn({2, 8, 5});
  const auto y = unit->forward(x).to(torch::kDouble);
  const auto q = unit->query(x).to(torch::kDouble), k = unit->key(x).to(torch::kDouble), v = unit->value(x).to(torch::kDouble);
  const auto xd = x.to(torch::kDouble);
  for (std::int64_t b = 0; b < 2; ++b)
    for (std::int64_t i = 0; i < 5; ++i) {
      std::vector<double> logits(5);
      double top = -1e300, norm = 0;
      for (std::int64_t j = 0; j < 5; ++j) {
        for (std::int64_t c = 0; c < 2; ++c) logits[j] += q[b][c][i].item<double>() * k[b][c][j].item<double>();
        top = std::max(top, logits[j]);
      }
      for (auto& l : logits) norm += (l = std::exp(l - top));
      for (std::int64_t c = 0; c < 8; ++c) {
        double sum = 0;
        for (std::int64_t j = 0; j < 5; ++j) sum += v[b][c][j].item<double>() * logits[j] / norm;
        EXPECT_NEAR(y[b][c][i].item<double>(), 0.7 * sum + xd[b][c][i].item<double>(), 1e-5) << b << " " << c << " " << i;
      }
    }
}

TEST(Baselines, DiscriminatorStepSeparatesRealFromFake) {
  torch::manual_seed(4);
  const auto net = make_model(smoke("pugan"));
  const auto n = net->config.patch_points;
  const auto real = torch::rand({2, 2 * n, 3}) - 0.5;
  const auto fake = net->forward(real.narrow(1, 0, n)).detach();
  torch::optim::Adam adam(net->discriminator()->parameters(), torch::optim::AdamOptions(3e-3));
  double first = 0, last = 0;
  for (int step = 0; step < 10; ++step) {
    adam.zero_grad();
    const auto d = discriminator_objective(*net, fake, real);
    d.backward();
    adam.step();
    (step == 0 ? first : last) = d.item<double>();
  }
  EXPECT_LT(last, first);
  EXPECT_THROW(discriminator_objective(*make_model(smoke("punet")), fake, real), std::logic_error);
}

TEST(Baselines, CheckpointsRoundTripThroughLoadModel) {
  ScratchDir dir("pcdist_baselines_ckpt");
  for (const std::string name : {"punet", "3pu", "pugan", "fcae", "punet+base", "3pu+base", "pugan+base"}) {
    torch::manual_seed(5);
    const bool with_base = name.ends_with("+base");
    const std::string m = with_base ? name.substr(0, name.size() - 5) : name;
    const auto c = with_base ? smoke_with_base(m) : smoke(m);
    const auto net = make_model(c);
    torch::optim::Adam adam(net->generator_parameters(), torch::optim::AdamOptions(1e-3));
    std::unique_ptr<torch::optim::Adam> critic;
    if (net->discriminator()) critic = std::make_unique<torch::optim::Adam>(net->discriminator()->parameters(), torch::optim::AdamOptions(1e-3));
    const auto path = dir.file(name + ".pt");
    save_checkpoint(path, *net, &adam, CheckpointMeta{c, m == "fcae" ? "swd" : published_loss(m), 1, 2, 5, "sim:3"}, critic.get());
    CheckpointMeta meta;
    const auto back = load_model(path, &meta);
    EXPECT_EQ(meta.config.model, m);
    EXPECT_EQ(meta.config.base, c.base);
    EXPECT_EQ(meta.config.sensor_features, c.sensor_features);
    const auto a = net->named_parameters(), b = back->named_parameters();
    ASSERT_EQ(a.size(), b.size()) << m;
    for (const auto& item : a) EXPECT_TRUE(torch::equal(item.value(), b[item.key()])) << m << " " << item.key();
    if (m == "pugan") {
      EXPECT_NE(dynamic_cast<PuGanImpl*>(back.get()), nullptr);
    }
    auto other = smoke(m == "punet" ? "3pu" : "punet");
    const auto wrong = make_model(other);
    EXPECT_THROW(load_checkpoint(path, *wrong, nullptr), std::runtime_error) << m;
  }
}

TEST(Grouping, BallQueryMatchesBruteForce) {
  torch::manual_seed(6);
  const auto xyz = torch::rand({2, 40, 3});
  const auto centres = xyz.narrow(1, 0, 5);
  const double radius = 0.3;
  const std::int64_t k = 6;
  const auto idx = ball_query(centres, xyz, radius, k);
  ASSERT_EQ(idx.sizes(), (std::vector<std::int64_t>{2, 5, k}));
  for (std::int64_t b = 0; b < 2; ++b)
    for (std::int64_t m = 0; m < 5; ++m) {
      std::vector<std::pair<double, std::int64_t>> d;
      for (std::int64_t j = 0; j < 40; ++j) d.push_back({(xyz[b][j] - centres[b][m]).norm().item<double>(), j});
      std::sort(d.begin(), d.end());
      for (std::int64_t t = 0; t < k; ++t) {
        const auto expected = d[static_cast<std::size_t>(t)].first <= radius ? d[static_cast<std::size_t>(t)].second : d[0].second;
        EXPECT_EQ(idx[b][m][t].item<std::int64_t>(), expected) << b << " " << m << " " << t;
      }
    }
  const auto rows = gather_rows(xyz, idx.select(2, 0));
  EXPECT_TRUE(torch::equal(rows, centres));  // each centre is its own nearest point
}

}  // namespace
}  // namespace pcdist::upsampler
