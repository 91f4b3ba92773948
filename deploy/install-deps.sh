#!/usr/bin/env bash
# Installs the Debian packages FCS needs to build, test, run and plot, and the tests' JavaScript
# packages (tests/js_workspace.sh: one npm workspace, from npm's cache when it has them).
# Idempotent: apt-get and npm skip what is already installed. Needs root (or sudo) for apt-get.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  ccache ninja-build                         # deploy/cmake-args.sh: compiler cache, and Ninja for new build dirs
  libfastrtps-dev fastddsgen fastdds-tools   # Fast DDS 2.9, IDL generator, fastdds CLI
  cyclonedds-dev cyclonedds-tools            # tests/interop: Cyclone DDS 0.10 and its idlc (docs/INTEROP.md)
  libeigen3-dev libslicot-dev                # linear algebra, SB02MD Riccati solver
  libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libzstd-dev liblz4-dev
  clang libclang-rt-14-dev                   # deploy/test-hardening.sh: libFuzzer, ASan/UBSan runtimes
  clang-format-14 clang-tidy-14              # deploy/check-style.sh (14: the version .clang-format is checked with)
  flake8 shellcheck                          # deploy/check-style.sh: the Python and the shell scripts
  python3-matplotlib python3-numpy           # fcs-plot (run by /usr/bin/python3)
  procps psmisc                              # pgrep/pkill/killall for the launcher
  parallel                                   # GNU parallel: fcs-campaign shards (tests/campaign, docs/CAMPAIGNS.md)
  slurm-wlm munge                            # deploy/slurm-campaign.sh; tests/campaign starts a one-node cluster
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev  # fcs-bridge: WebSocket server on standalone asio, JSON
  chromium fonts-dejavu-core                 # tests/bridge: the dashboard page in a real (headless) browser
  openssl libssl-dev                         # deploy/security/make-keystore.sh; libcrypto for the enclave checks
  tcpdump                                    # tests/security: what SIGN and ENCRYPT leave on the wire
  iproute2 nftables iputils-ping             # deploy/netns.sh, deploy/netfault.sh, tests/network (docs/DEPLOY.md)
  systemd                                    # systemd-analyze verify of deploy/systemd (tests/network)
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

# Node.js + npm for the tests' JavaScript (tests/mcap/js: the official @mcap/core reader;
# tests/bridge/js: the Foxglove client, puppeteer-core). Only when missing: a machine may have its
# own Node.js (e.g. a nodesource build that bundles npm), which Debian's npm package would conflict with.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

./tests/js_workspace.sh install
