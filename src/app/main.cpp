// glint — command-line entry point. Parsing only: the work lives in the library.
#include "commands.h"

#include <glint/core/error.h>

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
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
