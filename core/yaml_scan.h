#pragma once
// Checks of YAML text that yaml-cpp's Node API cannot make, run before the text is loaded
// (core/config.h uses it for every configuration and parameter file):
//  - a key given twice in one mapping (the Node API keeps one of them silently);
//  - a second document after `---` (YAML::Load reads the first only);
//  - the size after alias expansion: `*name` repeats the anchored node, so a kilobyte of
//    nested aliases can stand for 10^9 values; the count is bounded before anything expands;
//  - nesting depth and keys that are not text.
// They run on yaml-cpp's event parser (YAML::Parser with an EventHandler), which reports every
// key and alias as it reads them, with its line, and builds nothing.

#include <cstddef>
#include <string>

namespace heliadapt {

struct YamlScanLimits {
  /// Values (scalars, mappings, sequences, keys included) after expanding aliases. The largest
  /// shipped file (a parameter file) has about 800.
  std::size_t max_values = 200000;
  /// Nesting of mappings and sequences (the readers recurse once per level).
  int max_depth = 64;
};

/// Throws InputError (file `file_label`, the line and dotted key) at the first duplicate key,
/// non-text key, second document, or limit exceeded; and for a YAML syntax error.
void ScanYaml(const std::string& text, const std::string& file_label, const YamlScanLimits& limits = {});

}  // namespace heliadapt
