#include "client/cli/adjust_config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace geotraj::client {

namespace {

std::string where(const std::string &path, const YAML::Mark &mark) {
    return mark.is_null() ? path : path + ":" + std::to_string(mark.line + 1);
}

// The text apply_setting takes: a scalar as it is, a list of scalars joined by commas.
std::string setting_text(const std::string &path, const YAML::Node &key_node, const YAML::Node &value) {
    const std::string key = key_node.Scalar();
    if (value.IsScalar()) {
        return value.Scalar();
    }
    if (value.IsSequence()) {
        std::string joined;
        for (std::size_t i = 0; i < value.size(); ++i) {
            if (!value[i].IsScalar()) {
                throw std::runtime_error(where(path, key_node.Mark()) + ": setting " + key +
                                         ": expected a list of numbers such as [x, y, z]");
            }
            joined += (i == 0 ? "" : ",") + value[i].Scalar();
        }
        return joined;
    }
    throw std::runtime_error(where(path, key_node.Mark()) + ": setting " + key +
                             (value.IsNull() ? " has no value" : ": expected a value or a list such as [x, y, z]"));
}

// The geotrajd config (deploy/geotrajd.yaml) has these sections; the settings are in `engine:`.
bool is_daemon_config(const YAML::Node &root) {
    for (const char *section : {"engine", "database", "lcm_url", "channels", "recorder", "worker", "log"}) {
        if (root[section]) {
            return true;
        }
    }
    return false;
}

YAML::Node load_yaml(const std::string &path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw std::runtime_error("cannot open " + path + ": it is a directory");
    }
    std::ifstream probe(path);
    if (!probe) {
        throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    }
    try {
        return YAML::Load(probe);
    } catch (const YAML::Exception &e) {
        throw std::runtime_error(where(path, e.mark) + ": not valid YAML: " + e.msg);
    }
}

} // namespace

adjust::AdjustConfig load_adjust_config(const std::string &path) {
    const YAML::Node root = load_yaml(path);
    if (root.IsNull()) {
        throw std::runtime_error(path + ": no settings");
    }
    if (!root.IsMap()) {
        throw std::runtime_error(where(path, root.Mark()) + ": expected a map of settings (key: value)");
    }
    adjust::AdjustConfig config;
    const YAML::Node engine = root["engine"];
    if (is_daemon_config(root) && !engine) {
        return config; // a geotrajd config without engine settings: the defaults
    }
    if (engine && !engine.IsMap()) {
        throw std::runtime_error(where(path, engine.Mark()) + ": the engine section must be a map of settings");
    }
    const YAML::Node settings = engine ? engine : root;
    // imu_grade first: the other keys override its preset whatever their order
    for (const bool grade : {true, false}) {
        for (const auto &kv : settings) {
            const std::string key = kv.first.Scalar();
            if ((key == "imu_grade") != grade) {
                continue;
            }
            const std::string value = setting_text(path, kv.first, kv.second);
            try {
                adjust::apply_setting(config, key, value);
            } catch (const std::invalid_argument &e) {
                throw std::runtime_error(where(path, kv.first.Mark()) + ": " + e.what());
            }
        }
    }
    try {
        adjust::validate(config);
    } catch (const std::invalid_argument &e) {
        throw std::runtime_error(path + ": " + e.what());
    }
    return config;
}

void apply_key_value(adjust::AdjustConfig &config, std::string_view key_value) {
    const std::size_t eq = key_value.find('=');
    if (eq == std::string_view::npos || eq == 0) {
        throw std::invalid_argument("--set " + std::string(key_value) + ": expected key=value");
    }
    adjust::apply_setting(config, key_value.substr(0, eq), key_value.substr(eq + 1));
}

} // namespace geotraj::client
