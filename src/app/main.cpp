// glint — command-line entry point. Parsing only: the work lives in the library.
#include "commands.h"

#include <glint/core/error.h>
#include <glint/core/memory_limit.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"glint: glints on high-resolution normal maps (Loubet et al. 2020)", "glint"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "glint 0.1.0");
  glint::app::add_normalmap_command(app);
  glint::app::add_ndf_command(app);
  glint::app::add_compare_command(app);
  glint::app::add_merge_command(app);
  glint::app::add_render_command(app);
  // Every command reads images or builds maps: each takes the memory limit that big
  // allocations are checked against before they are made.
  for (CLI::App* cmd : app.get_subcommands([](CLI::App*) { return true; }))
    cmd->add_option_function<std::string>(
           "--max-memory",
           [](const std::string& size) { glint::set_memory_limit(glint::parse_memory_size(size)); },
           "Refuse work that would take more memory than SIZE (512M, 8G, ...) before allocating it; "
           "default: this machine's memory, or its cgroup or ulimit -v limit if lower")
        ->type_name("SIZE");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Usage errors as every other error: one line, exit code 2.
    std::fprintf(stderr, "glint: error: %s (see glint --help)\n", e.what());
    return 2;
  } catch (const glint::app::Interrupted& e) {
    return 128 + e.signal;
  } catch (const glint::Error& e) {
    std::fprintf(stderr, "glint: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glint: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
