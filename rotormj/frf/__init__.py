"""rotormj.frf"""
