# Publish the page to GitHub Pages from `./build.sh dist` (docs/embedding.md,
# "Deploy"). In the repository's settings, Pages > Source: "GitHub Actions".
# The dist folder is built output (.gitignore): nothing is committed.
name: pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 45
    steps:
      - uses: actions/checkout@v4
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin
            ~/.cargo/registry
            target
          key: pages-${{ runner.os }}-${{ hashFiles('Cargo.lock', 'web/package-lock.json') }}
      # Installs what it needs (wasm target, wasm-bindgen-cli pinned to
      # Cargo.lock, npm ci in web/ with binaryen's wasm-opt), then builds.
      - run: ./build.sh dist dist
      - uses: actions/upload-pages-artifact@v3
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
