// `cohesim keys`: every case key with its default, unit and meaning.
#include <cstdio>

#include "app/cli/commands.hpp"
#include "engine/case.hpp"

namespace cohesim::app {

Command add_keys_command(CLI::App& app) {
  auto* sub = app.add_subcommand("keys", "List every case key with its default, unit and meaning");
  auto markdown = std::make_shared<bool>(false);
  sub->add_flag("--markdown", *markdown, "Print a Markdown table");
  return [markdown] {
    if (*markdown) std::printf("| key | default | unit | meaning |\n|---|---|---|---|\n");
    for (const auto& k : case_key_table()) {
      if (*markdown)
        std::printf("| `%s` | `%s` | %s | %s |\n", k.key.c_str(), k.default_value.c_str(), k.unit.c_str(),
                    k.doc.c_str());
      else
        std::printf("%-26s = %-22s %-8s %s\n", k.key.c_str(), k.default_value.c_str(),
                    k.unit.empty() ? "" : ("[" + k.unit + "]").c_str(), k.doc.c_str());
    }
    return 0;
  };
}

}  // namespace cohesim::app
