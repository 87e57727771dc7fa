# GitLab CI: a closed-loop smoke test of the navigation stack in every pipeline. Copy to
# .gitlab-ci.yml. The job runs scenarios/ci_smoke.yaml, whose expectations fail it (exit 3) when
# the robot no longer repeats its route well enough, publishes the JUnit report (shown in merge
# requests), keeps the results as artifacts, and on other branches fails on a regression against
# the default branch's last successful run of this job, fetched through the job-artifacts API.
ci-smoke:
  image: debian:12
  stage: test
  script:
    - bash tools/setup.sh
    - cmake --preset release
    - cmake --build --preset release -j "$(nproc)"
    - ./build/release/scenarios/vtrbench run scenarios/ci_smoke.yaml --out results/ci_smoke --junit results/junit.xml --summary-md results/summary.md
    - |
      if [ "$CI_COMMIT_REF_NAME" != "$CI_DEFAULT_BRANCH" ]; then
        apt-get install -y -qq curl unzip
        curl --fail --location --header "JOB-TOKEN: $CI_JOB_TOKEN" --output baseline.zip \
          "$CI_API_V4_URL/projects/$CI_PROJECT_ID/jobs/artifacts/$CI_DEFAULT_BRANCH/download?job=ci-smoke"
        unzip -q baseline.zip -d baseline
        ./build/release/scenarios/vtrbench diff baseline/results/ci_smoke results/ci_smoke
      fi
  artifacts:
    when: always
    paths:
      - results/
    reports:
      junit: results/junit.xml
