# The last step: the SHA-256 of every file the workflow wrote, checked by sha256sum -c.


rule manifest:
    input:
        manifest_files(),
    output:
        "results/MANIFEST.sha256",
    log:
        "results/logs/manifest.log",
    conda:
        "../envs/flexmech.yaml"
    script:
        "../scripts/manifest.py"
