#pragma once
// The item settings of a jobs file — size, seed, passes — read the one way at the top level
// and in `vary:`, and the old names they still answer to. Internal to the jobs reader
// (jobs_file.cpp); each reader reports its error at the value's line and column.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "graph/diagnostics.h"

namespace strata::batch::settings {

bool toInt(const YAML::Node& n, int64_t& out);
bool toDouble(const std::string& s, double& out);  // finite numbers only, a leading + allowed

// Each: true and `out` set, or false and the error in `diags`.
bool readSize(const YAML::Node& n, const std::string& file, Diagnostics& diags, std::string& out);
bool readSeed(const YAML::Node& n, const std::string& file, Diagnostics& diags, uint32_t& out);
bool readPasses(const YAML::Node& n, const std::string& file, Diagnostics& diags, int& out);

// The item settings by their names now, for messages and for telling them from graph targets.
const std::vector<std::string>& names();
// "passes" for "frames": accumulation passes were called frames before shots existed, and
// jobs files written then still say so. Any other key as it is.
std::string currentName(const std::string& key);
bool isItemSetting(const std::string& key);  // a name now or an old one
// " — did you mean 'x'?" (or the valid keys) for an unknown key: a near miss of an old name
// ("frame") suggests its name now ("passes").
std::string suggestKey(const std::string& key, const std::vector<std::string>& allowed);

// An old name in `map` at `key` (the node of the key itself): with the new name beside it an
// error (one value, two names), else a warning that it still works. False after an error.
bool acceptOldName(const YAML::Node& map, const std::string& key, const YAML::Node& keyNode,
                   const std::string& where, const std::string& file, Diagnostics& diags,
                   std::vector<Diagnostic>& warnings);

}  // namespace strata::batch::settings
