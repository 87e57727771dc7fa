# GitHub Actions: a closed-loop smoke test of the navigation stack on every push and pull request.
# Copy to .github/workflows/vtrbench.yml. The job runs scenarios/ci_smoke.yaml, whose expectations
# fail it (exit 3) when the robot no longer repeats its route well enough, publishes the JUnit
# report and the Markdown summary, and fails on a regression against the default branch's last
# successful run of this workflow, whose results it keeps as the artifact `vtrbench-ci-smoke`.
name: vtrbench
on:
  push:
  pull_request:
jobs:
  ci-smoke:
    runs-on: ubuntu-latest
    container: debian:12
    permissions:
      contents: read
      actions: read
      checks: write
    steps:
      - uses: actions/checkout@v4
      - name: Build
        run: |
          bash tools/setup.sh
          cmake --preset release
          cmake --build --preset release -j "$(nproc)"
      - name: Closed loop with expectations
        run: |
          ./build/release/scenarios/vtrbench run scenarios/ci_smoke.yaml --out results/ci_smoke \
            --junit results/junit.xml --summary-md results/summary.md
      - name: Summary page
        if: always()
        run: cat results/summary.md >> "$GITHUB_STEP_SUMMARY"
      - name: Publish JUnit
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: results/junit.xml
      - name: Keep the results
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: vtrbench-ci-smoke
          path: results/ci_smoke
      - name: Baseline of the default branch
        if: github.ref_name != github.event.repository.default_branch
        env:
          GH_TOKEN: ${{ github.token }}
        run: |
          apt-get install -y -qq gh
          run_id=$(gh run list --repo "$GITHUB_REPOSITORY" --workflow vtrbench \
            --branch "${{ github.event.repository.default_branch }}" --status success --limit 1 \
            --json databaseId --jq '.[0].databaseId')
          gh run download "$run_id" --repo "$GITHUB_REPOSITORY" --name vtrbench-ci-smoke \
            --dir baseline/ci_smoke
      - name: Regression against the baseline
        if: github.ref_name != github.event.repository.default_branch
        run: ./build/release/scenarios/vtrbench diff baseline/ci_smoke results/ci_smoke
