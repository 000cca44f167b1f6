# The analyses the report shows, each a table with its caption: the run's speed from its
# benchmarks, the accuracy targets, the intervals' coverage as the report pools it, the
# headline configurations described and the cross-validation summarised. The report renders
# them (rule report); it computes nothing of its own.


rule speed_checks:
    input:
        unpack(speed_inputs),
    output:
        checks=report(
            "results/checks/speed_targets.csv",
            caption="../report/speed_targets.rst",
            category="Checks",
            labels={"check": "speed targets"},
        ),
        times=report(
            "results/checks/rule_times.csv",
            caption="../report/rule_times.rst",
            category="Checks",
            labels={"check": "time per rule"},
        ),
    log:
        "results/logs/speed_checks/speed_checks.log",
    benchmark:
        "results/benchmarks/speed_checks/speed_checks.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        # the run's cores: the rates and the whole run's bound are per core
        cores=run_cores(),
    script:
        "../scripts/speed_checks.py"


rule ingest_summary:
    input:
        self_check="results/{mset}/self_check.csv",
        benchmarks=ingest_benchmarks,
    output:
        report(
            "results/checks/{mset}_ingest.csv",
            caption="../report/ingest_summary.rst",
            category="Checks",
            labels={"check": "M-Cube ingest"},
        ),
    log:
        "results/logs/ingest_summary/{mset}.log",
    benchmark:
        "results/benchmarks/ingest_summary/{mset}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/ingest_summary.py"


rule accuracy_targets:
    input:
        targets="resources/accuracy_targets.csv",
        protocols=protocol_tables(),
        tables=report_table_files(),
    output:
        report(
            "results/checks/accuracy_targets.csv",
            caption="../report/accuracy_targets.rst",
            category="Checks",
            labels={"check": "accuracy targets"},
        ),
    log:
        "results/logs/accuracy_targets/accuracy_targets.log",
    benchmark:
        "results/benchmarks/accuracy_targets/accuracy_targets.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        coverage=MODEL["interval_coverage"],
    script:
        "../scripts/accuracy_targets.py"


rule coverage_summary:
    input:
        tables=coverage_tables,
        targets="resources/accuracy_targets.csv",
    output:
        report(
            "results/checks/coverage_by_{by}.csv",
            caption="../report/coverage_summary.rst",
            category="Checks",
            labels={"check": "coverage by {by}"},
        ),
    log:
        "results/logs/coverage_summary/{by}.log",
    benchmark:
        "results/benchmarks/coverage_summary/{by}.tsv"
    wildcard_constraints:
        by="|".join(COVERAGE_BY),
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        extreme_levels=config["split"]["extreme_levels"],
    script:
        "../scripts/coverage_summary.py"


rule configurations:
    output:
        report(
            "results/checks/configurations.csv",
            caption="../report/configurations.rst",
            category="Checks",
            labels={"check": "configurations"},
        ),
    log:
        "results/logs/configurations/configurations.log",
    benchmark:
        "results/benchmarks/configurations/configurations.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        variants=headline_variants(),
    script:
        "../scripts/configurations.py"


rule cv_summary:
    input:
        cv_files(),
    output:
        report(
            "results/tables/cv_summary.csv",
            caption="../report/cv_summary.rst",
            category="Tables",
            labels={"table": "cross-validation summary"},
        ),
    log:
        "results/logs/cv_summary/cv_summary.log",
    benchmark:
        "results/benchmarks/cv_summary/cv_summary.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/cv_summary.py"


rule sim_to_real:
    input:
        predictions=sim_to_real_predictions(),
        status=expand("results/{dataset}/status.csv", dataset=TESTED_ONLY),
        skipped=expand("results/{dataset}/skipped_counts.csv", dataset=TESTED_ONLY),
        evidence=expand("results/{dataset}/evidence.csv", dataset=TESTED_ONLY),
        targets="resources/transfer_targets.csv",
    output:
        report(
            "results/checks/sim_to_real.csv",
            caption="../report/sim_to_real.rst",
            category="Checks",
            labels={"check": "sim → real"},
        ),
    log:
        "results/logs/sim_to_real/sim_to_real.log",
    benchmark:
        "results/benchmarks/sim_to_real/sim_to_real.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        labels=sim_to_real_labels(),
        tests_on=TESTED_ONLY,
        coverage=MODEL["interval_coverage"],
    script:
        "../scripts/sim_to_real.py"


rule same_objects:
    input:
        real=sim_to_real_predictions(),
        simulated=[path for path, _ in same_object_entries()],
    output:
        report(
            "results/checks/same_objects.csv",
            caption="../report/same_objects.rst",
            category="Checks",
            labels={"check": "same objects in simulation"},
        ),
    log:
        "results/logs/same_objects/same_objects.log",
    benchmark:
        "results/benchmarks/same_objects/same_objects.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    params:
        labels=sim_to_real_labels(),
        simulated_labels=[labels for _, labels in same_object_entries()],
    script:
        "../scripts/same_objects.py"
