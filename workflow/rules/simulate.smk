# The simulated datasets (`simset`: sim, and sim_mujoco for the engine transfer): the cube grid x
# push profiles, simulated in independent shards by the dataset's engine, then merged into the
# push store results/<simset>/pushes.h5.


rule cube_grid:
    output:
        "results/{simset}/cubes.csv",
    log:
        "results/logs/cube_grid/{simset}.log",
    benchmark:
        "results/benchmarks/cube_grid/{simset}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        mass_kg=config["cube_grid"]["mass_kg"],
        friction=config["cube_grid"]["friction"],
        edge_m=config["cube_grid"]["edge_m"],
        cube_insert=cube_insert,
        seed=config["seed"],
    script:
        "../scripts/cube_grid.py"


rule push_profiles:
    output:
        "results/profiles.csv",
    log:
        "results/logs/push_profiles/profiles.log",
    benchmark:
        "results/benchmarks/push_profiles/profiles.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        cfg=config["push_profiles"],
    script:
        "../scripts/push_profiles.py"


rule simulate:
    input:
        cubes="results/{simset}/cubes.csv",
        profiles="results/profiles.csv",
    output:
        temp("results/{simset}/shards/{scatteritem}.h5"),
    log:
        "results/logs/simulate/{simset}/{scatteritem}.log",
    benchmark:
        "results/benchmarks/simulate/{simset}/{scatteritem}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=120,
    params:
        shard=shard_index,
        n_shards=config["simulate"]["shards"],
        simulate=simulate_settings,
        contact_force_n=config["signals"]["contact_force_n"],
        seed=config["seed"],
    script:
        "../scripts/simulate.py"


rule merge_shards:
    input:
        gather.shard("results/{{simset}}/shards/{scatteritem}.h5"),
    output:
        "results/{simset}/pushes.h5",
    log:
        "results/logs/merge_shards/{simset}.log",
    benchmark:
        "results/benchmarks/merge_shards/{simset}.tsv"
    priority: GATE_PRIORITY
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/merge_shards.py"


rule engine_checks:
    output:
        report(
            "results/engine_checks.csv",
            caption="../report/engine_checks.rst",
            category="Dataset",
            labels={"dataset": "simulated", "table": "physics engines"},
        ),
    log:
        "results/logs/engine_checks/engine_checks.log",
    benchmark:
        "results/benchmarks/engine_checks/engine_checks.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        simulate=config["simulate"],
        contact_force_n=config["signals"]["contact_force_n"],
    script:
        "../scripts/engine_checks.py"


# the host's one-job rate, which the whole run's time is read beside (speed target host_rate):
# one job with every core reserved, so nothing runs beside it
rule host_rate:
    output:
        "results/host_rate.csv",
    log:
        "results/logs/host_rate/host_rate.log",
    benchmark:
        "results/benchmarks/host_rate/host_rate.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: host_threads()
    resources:
        mem_mb=500,
        runtime=5,
    params:
        cube_grid=config["cube_grid"],
        push_profiles=config["push_profiles"],
        simulate=simulate_settings_of(HOST_RATE_DATASET),
        contact_force_n=config["signals"]["contact_force_n"],
        n_pushes=HOST_RATE_PUSHES,
        seed=config["seed"],
    script:
        "../scripts/host_rate.py"
