// Reading geotrajd's YAML config: each section checked key by key, errors with file and line.
#include "service/daemon_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace geotraj::service {

namespace {

[[noreturn]] void config_error(const std::string &path, const YAML::Node &node, const std::string &what) {
    throw std::runtime_error(path + ":" + std::to_string(node.Mark().line + 1) + ": " + what);
}

std::string scalar(const std::string &path, const YAML::Node &node, const std::string &key) {
    if (!node.IsScalar()) {
        config_error(path, node, "'" + key + "' must be a single value");
    }
    return node.as<std::string>();
}

double number(const std::string &path, const YAML::Node &node, const std::string &key) {
    const std::string text = scalar(path, node, key);
    size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception &) {
        used = 0;
    }
    if (used != text.size() || !(value >= 0.0)) {
        config_error(path, node, "'" + key + "' must be a non-negative number, not '" + text + "'");
    }
    return value;
}

// A list of distinct, non-empty names ([] or no key: none).
std::vector<std::string> name_list(const std::string &path, const YAML::Node &node, const std::string &key) {
    if (node.IsNull()) {
        return {};
    }
    if (!node.IsSequence()) {
        config_error(path, node, "'" + key + "' must be a list of names, e.g. [D-GEOT, D-GEOA]");
    }
    std::vector<std::string> names;
    for (const auto &item : node) {
        const std::string name = scalar(path, item, key);
        if (name.empty()) {
            config_error(path, item, "'" + key + "' holds an empty name");
        }
        for (const std::string &earlier : names) {
            if (earlier == name) {
                config_error(path, item, "'" + key + "' lists '" + name + "' twice");
            }
        }
        names.push_back(name);
    }
    return names;
}

// Calls fn(key, value) for each entry of a mapping section; rejects keys not in `known`.
template <class Fn>
void for_each_entry(const std::string &path, const YAML::Node &section, const std::string &name,
                    const std::vector<std::string> &known, Fn fn) {
    if (!section) {
        return;
    }
    if (!section.IsMap()) {
        config_error(path, section, "'" + name + "' must be a mapping");
    }
    for (const auto &entry : section) {
        const std::string key = entry.first.as<std::string>();
        bool ok = known.empty();
        for (const std::string &k : known) {
            ok = ok || k == key;
        }
        if (!ok) {
            config_error(path, entry.first, "unknown key '" + name + "." + key + "'");
        }
        fn(key, entry.second);
    }
}

} // namespace

DaemonConfig load_config(const std::string &path) {
    DaemonConfig c;
    if (path.empty()) {
        return c;
    }
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile &) {
        throw std::runtime_error("cannot read config file '" + path + "'");
    } catch (const YAML::Exception &e) {
        throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
    }
    if (root.IsNull()) {
        return c;
    }
    if (!root.IsMap()) {
        throw std::runtime_error(path + ": the config must be a mapping of sections");
    }
    for (const auto &entry : root) {
        const std::string key = entry.first.as<std::string>();
        const YAML::Node &v = entry.second;
        if (key == "database") {
            c.database = scalar(path, v, key);
        } else if (key == "lcm_url") {
            c.lcm_url = scalar(path, v, key);
        } else if (key == "channels") {
            for_each_entry(path, v, key, {"imu", "dgps", "mission", "trajectory", "solution", "status"},
                           [&](const std::string &k, const YAML::Node &n) {
                               const std::string name = scalar(path, n, k);
                               if (k == "imu") {
                                   c.recorder.imu_channel = name;
                               } else if (k == "dgps") {
                                   c.recorder.dgps_channel = name;
                               } else if (k == "mission") {
                                   c.recorder.mission_channel = name;
                               } else if (k == "trajectory") {
                                   c.trajectory_channel = name;
                               } else if (k == "solution") {
                                   c.solution_channel = name;
                               } else {
                                   c.status_channel = name;
                               }
                           });
        } else if (key == "recorder") {
            for_each_entry(path, v, key,
                           {"auto_close_s", "queue_capacity", "lcm_queue_capacity", "flush_interval_ms", "heartbeat_s",
                            "sources", "control_sources"},
                           [&](const std::string &k, const YAML::Node &n) {
                               if (k == "sources" || k == "control_sources") {
                                   (k == "sources" ? c.recorder.sources : c.recorder.control_sources) =
                                       name_list(path, n, "recorder." + k);
                                   return;
                               }
                               const double x = number(path, n, k);
                               if (k == "auto_close_s") {
                                   c.recorder.auto_close_after = std::chrono::milliseconds(std::llround(x * 1000));
                               } else if (k == "queue_capacity") {
                                   c.recorder.queue_capacity = static_cast<size_t>(x);
                               } else if (k == "lcm_queue_capacity") {
                                   c.recorder.lcm_queue_capacity = static_cast<int>(x);
                               } else if (k == "flush_interval_ms") {
                                   if (x > 200.0 || x <= 0.0) {
                                       config_error(path, n, "'recorder.flush_interval_ms' must be in (0, 200]");
                                   }
                                   c.recorder.flush_interval = std::chrono::milliseconds(std::llround(x));
                               } else {
                                   c.heartbeat_interval = std::chrono::milliseconds(std::llround(x * 1000));
                               }
                           });
        } else if (key == "worker") {
            for_each_entry(path, v, key, {"enabled", "poll_interval_ms"},
                           [&](const std::string &k, const YAML::Node &n) {
                               if (k == "enabled") {
                                   const std::string text = scalar(path, n, k);
                                   if (text != "true" && text != "false") {
                                       config_error(path, n, "'worker.enabled' must be true or false");
                                   }
                                   c.worker_enabled = text == "true";
                               } else {
                                   c.worker_poll_interval = std::chrono::milliseconds(std::llround(number(path, n, k)));
                               }
                           });
        } else if (key == "log") {
            for_each_entry(path, v, key, {"level", "file"}, [&](const std::string &k, const YAML::Node &n) {
                (k == "level" ? c.log_level : c.log_file) = n.IsNull() ? std::string() : scalar(path, n, k);
            });
        } else if (key == "engine") {
            for_each_entry(path, v, key, {}, [&](const std::string &k, const YAML::Node &n) {
                if (n.IsSequence()) {
                    std::string joined;
                    for (const auto &item : n) {
                        if (!joined.empty()) {
                            joined += ',';
                        }
                        joined += scalar(path, item, k);
                    }
                    c.engine[k] = joined;
                } else {
                    c.engine[k] = scalar(path, n, k);
                }
            });
        } else {
            config_error(path, entry.first, "unknown section '" + key + "'");
        }
    }
    return c;
}

adjust::AdjustConfig engine_config(const DaemonConfig &c) {
    adjust::AdjustConfig engine;
    adjust::apply_settings(engine, c.engine);
    adjust::validate(engine);
    return engine;
}

} // namespace geotraj::service
