#include "pcdist/upsampler/checkpoint.hpp"

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pcdist/metrics_json/spec_json.hpp"

namespace pcdist::upsampler {
namespace {

nlohmann::json loss_options_json(const std::map<std::string, metrics::OptionValue>& options) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : options) j[k] = metrics::to_json(v);
  return j;
}

nlohmann::json checkpoint_splits_json(const CheckpointMeta& m) {
  return {{"file_hash", m.splits_hash}, {"train", m.train_split}, {"validation", m.val_split}};
}

nlohmann::json meta_json(const CheckpointMeta& m) {
  return {{"format", kPatchModelFormat}, {"config", to_json(m.config)}, {"loss", m.loss},
          {"loss_options", loss_options_json(m.loss_options)}, {"epoch", m.epoch}, {"step", m.step},
          {"seed", m.seed}, {"data", m.data}, {"revision", m.revision}, {"last_loss", m.last_loss},
          {"splits", checkpoint_splits_json(m)}};
}
}  // namespace

std::vector<std::string> provenance_differences(const CheckpointMeta& a, const CheckpointMeta& b) {
  std::vector<std::string> out;
  auto differ = [&](const std::string& what, const nlohmann::json& x, const nlohmann::json& y) {
    if (x != y) out.push_back(fmt::format("{}: {} vs {}", what, x.dump(), y.dump()));
  };
  const auto ca = to_json(a.config), cb = to_json(b.config);
  for (const auto& [key, value] : ca.items()) differ("config." + key, value, cb.contains(key) ? cb[key] : nlohmann::json());
  differ("loss", a.loss, b.loss);
  differ("loss_options", loss_options_json(a.loss_options), loss_options_json(b.loss_options));
  differ("seed", a.seed, b.seed);
  differ("data", a.data, b.data);
  differ("splits", checkpoint_splits_json(a), checkpoint_splits_json(b));
  differ("revision", a.revision, b.revision);
  return out;
}

void save_archive_atomically(const std::filesystem::path& path, torch::serialize::OutputArchive& archive) {
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  try {
    archive.save_to(tmp.string());
  } catch (const c10::Error& e) {
    throw std::runtime_error(fmt::format("{}: cannot write checkpoint: {}", path.string(), e.what_without_backtrace()));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot write checkpoint: {}", path.string(), ec.message()));
}

void save_checkpoint(const std::filesystem::path& path, PatchModel& net, torch::optim::Adam* optimizer,
                     const CheckpointMeta& meta, torch::optim::Adam* discriminator_optimizer) {
  torch::serialize::OutputArchive archive;
  archive.write("meta", c10::IValue(meta_json(meta).dump()));
  torch::serialize::OutputArchive model;
  net.save(model);
  archive.write("model", model);
  if (optimizer) {
    torch::serialize::OutputArchive opt;
    optimizer->save(opt);
    archive.write("optimizer", opt);
  }
  if (discriminator_optimizer) {
    torch::serialize::OutputArchive opt;
    discriminator_optimizer->save(opt);
    archive.write("discriminator_optimizer", opt);
  }
  save_archive_atomically(path, archive);
}

std::string CheckpointFile::format() const {
  return header.is_object() && header.contains("format") && header["format"].is_string() ? header["format"].get<std::string>()
                                                                                         : std::string();
}

CheckpointFile open_checkpoint(const std::filesystem::path& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  }
  CheckpointFile file;
  file.path = path;
  try {
    file.archive.load_from(path.string());
  } catch (const c10::Error& e) {
    throw std::runtime_error(fmt::format("{}: not a pcdist upsampler checkpoint ({})", path.string(),
                                         std::string(e.what_without_backtrace()).substr(0, 120)));
  }
  c10::IValue v;
  if (!file.archive.try_read("meta", v) || !v.isString())
    throw std::runtime_error(fmt::format("{}: not a pcdist upsampler checkpoint (no header)", path.string()));
  try {
    file.header = nlohmann::json::parse(v.toStringRef());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: bad checkpoint header: {}", path.string(), e.what()));
  }
  return file;
}

CheckpointMeta checkpoint_meta(const CheckpointFile& file) {
  try {
    const auto& j = file.header;
    if (j.at("format") != kPatchModelFormat) throw std::invalid_argument("unknown format");
    CheckpointMeta m;
    m.config = config_from_json(j.at("config"));
    m.loss = parse_loss(j.at("loss").get<std::string>());
    m.epoch = j.at("epoch").get<int>();
    m.step = j.at("step").get<std::int64_t>();
    m.seed = j.at("seed").get<std::uint64_t>();
    m.data = j.at("data").get<std::string>();
    // provenance added later: absent in older checkpoints
    if (j.contains("loss_options")) m.loss_options = metrics::options_from_json(metrics::find_metric(m.loss), j["loss_options"]);
    m.revision = j.value("revision", std::string("unknown"));
    m.last_loss = j.value("last_loss", 0.0);
    if (j.contains("splits")) {
      const auto& sp = j["splits"];
      m.splits_hash = sp.at("file_hash").get<std::string>();
      m.train_split = sp.at("train").get<std::string>();
      m.val_split = sp.at("validation").get<std::string>();
    }
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: bad checkpoint header: {}", file.path.string(), e.what()));
  }
}

namespace {
/// Loads the parameters (and optimiser states) of `file` into `net`, built with its configuration `meta`.
void load_parameters(CheckpointFile& file, const CheckpointMeta& meta, PatchModel& net, torch::optim::Adam* optimizer,
                     torch::optim::Adam* discriminator_optimizer) {
  if (!same_network(meta.config, net.config))
    throw std::runtime_error(fmt::format("{}: model of configuration '{}' ({}), expected '{}' ({})", file.path.string(),
                                         meta.config.name, to_json(meta.config).dump(), net.config.name,
                                         to_json(net.config).dump()));
  try {
    torch::serialize::InputArchive model;
    file.archive.read("model", model);
    net.load(model);
    if (optimizer) {
      torch::serialize::InputArchive opt;
      if (file.archive.try_read("optimizer", opt)) optimizer->load(opt);
    }
    if (discriminator_optimizer) {
      torch::serialize::InputArchive opt;
      if (file.archive.try_read("discriminator_optimizer", opt)) discriminator_optimizer->load(opt);
    }
  } catch (const c10::Error& e) {
    throw std::runtime_error(fmt::format("{}: cannot load parameters: {}", file.path.string(),
                                         std::string(e.what_without_backtrace()).substr(0, 200)));
  }
}
}  // namespace

CheckpointMeta read_checkpoint_meta(const std::filesystem::path& path) { return checkpoint_meta(open_checkpoint(path)); }

CheckpointMeta load_checkpoint(const std::filesystem::path& path, PatchModel& net, torch::optim::Adam* optimizer,
                               torch::optim::Adam* discriminator_optimizer) {
  auto file = open_checkpoint(path);
  return load_checkpoint(file, net, optimizer, discriminator_optimizer);
}

CheckpointMeta load_checkpoint(CheckpointFile& file, PatchModel& net, torch::optim::Adam* optimizer,
                               torch::optim::Adam* discriminator_optimizer) {
  const auto meta = checkpoint_meta(file);
  load_parameters(file, meta, net, optimizer, discriminator_optimizer);
  return meta;
}

PatchModelPtr load_model(CheckpointFile& file, CheckpointMeta* meta_out, const std::string* expected) {
  const auto meta = checkpoint_meta(file);
  if (expected && meta.config.name != *expected)
    throw std::runtime_error(fmt::format("{}: model of configuration '{}', expected '{}'", file.path.string(),
                                         meta.config.name, *expected));
  PatchModelPtr net = make_model(meta.config);
  load_parameters(file, meta, *net, nullptr, nullptr);
  net->eval();
  if (meta_out) *meta_out = meta;
  return net;
}

PatchModelPtr load_model(const std::filesystem::path& path, CheckpointMeta* meta_out, const std::string* expected) {
  auto file = open_checkpoint(path);
  return load_model(file, meta_out, expected);
}

}  // namespace pcdist::upsampler
