"""The ``bench`` command line: ``main`` (argparse, exit codes), ``commands`` one module per
subcommand, ``terminal`` tables, JSON and progress, ``json_schemas`` the schema of every ``--json``,
``reference`` the documentation's generated pages. Imports: any part of bench; no part imports it.
"""
