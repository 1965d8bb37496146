"""The client tests train each library on penaltyzoo through its own documented entry point;
they need the ``clients`` extra (``pip install -e ".[clients]"``) and skip without it."""
