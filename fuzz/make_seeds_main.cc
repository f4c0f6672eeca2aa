// fuzz_make_seeds SHARED_DATA CORPUS (make_seeds.cc).
#include "make_seeds.h"

int main(int argc, char** argv) {
  return pgff::fuzz::MakeSeedsMain(argc, argv);
}
