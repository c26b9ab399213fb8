// btftile: measured BTF -> seamless Wang BTF tiles -> dressed, rendered meshes.
#include "apps/btftile/commands.h"
#include "engine/util/error.h"

#include <fmt/format.h>

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{
      "btftile turns a bidirectional texture function (BTF) into seamless Wang BTF tiles,\n"
      "dresses meshes with them and renders the result.\n\n"
      "Typical pipeline:\n"
      "  btftile gen --preset wrinkles --size 128 -o wrinkles.btfraw\n"
      "  btftile compress wrinkles.btfraw -o wrinkles.shbtf\n"
      "  btftile decode wrinkles.shbtf --light 30,0 --view 0,0 -o look.png\n",
      "btftile"};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet may come after the subcommand too
  btf::app::GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "Print no progress or summaries (errors still go to stderr)");
  btf::app::Action action;
  btf::app::addCompressCommand(app, global, action);
  btf::app::addDecodeCommand(app, global, action);
  btf::app::addInfoCommand(app, global, action);
  btf::app::addBenchCommand(app, global, action);
  btf::app::addDevicesCommand(app, global, action);
  btf::app::addGenCommand(app, global, action);
  btf::app::addDressCommand(app, global, action);
  btf::app::addBatchCommand(app, global, action);
  btf::app::addPreviewCommand(app, global, action);
  btf::app::addSynthCommand(app, global, action);
  btf::app::addRenderCommand(app, global, action);
  btf::app::addViewCommand(app, global, action);
  btf::app::addTuneCommand(app, global, action);
  btf::app::addEditCommand(app, global, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (action) action();
  } catch (const btf::Error& e) {
    fmt::print(stderr, "btftile: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "btftile: unexpected error: {}\n", e.what());
    return 2;
  }
  return 0;
}
