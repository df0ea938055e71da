// imb: the one host CLI of imbrt. Subcommands are registered by their areas.
#include "tools/imb/commands.hpp"

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"imb - train, package, inspect and fault-test learned controllers"};
  app.require_subcommand(1);
  int exit_code = 0;
#if IMB_HAVE_BLOB
  imb::register_blob_commands(app, exit_code);
#endif
#if IMB_HAVE_TRAIN
  imb::register_train_commands(app, exit_code);
#endif
#if IMB_HAVE_CAMPAIGN
  imb::register_campaign_commands(app, exit_code);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imb: error: %s\n", e.what());
    return 1;
  }
  return exit_code;
}
